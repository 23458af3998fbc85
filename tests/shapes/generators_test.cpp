// Test-shape generators (docs/ALGORITHMS.md §10.4): counts, closed 2-manifolds with the right Euler
// characteristic, outward orientation, vertices on the surface; recorded quality numbers.

#include "core/shapes/generators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/shapes/reference_surfaces.h"
#include "core/util/errors.h"
#include "tests/shapes/mesh_checks.h"

namespace remesh::shapes {
namespace {

using test::angle_range_deg;
using test::count_folds;
using test::euler_characteristic;
using test::is_closed_manifold;
using test::mean_edge_length;
using test::signed_volume;

// Largest |F|/|grad F| over the vertices.
double max_surface_distance(const TriMesh& m, const ImplicitSurface& s) {
  double d = 0;
  for (auto v : m.vertices()) {
    const Vec3 x = m.point(v);
    d = std::max(d, std::abs(s.value(x)) / s.gradient(x).norm());
  }
  return d;
}

double min_face_area(const TriMesh& m) {
  double a = INFINITY;
  for (auto f : m.faces()) a = std::min(a, 0.5 * test::face_cross(m, f).norm());
  return a;
}

void expect_valid_closed(const TriMesh& m, const ImplicitSurface& s, int chi) {
  EXPECT_TRUE(is_closed_manifold(m)) << s.spec();
  EXPECT_EQ(euler_characteristic(m), chi) << s.spec();
  EXPECT_GT(signed_volume(m), 0.0) << s.spec();
  EXPECT_LT(max_surface_distance(m, s), 1e-12) << s.spec();
  EXPECT_GT(min_face_area(m), 0.0) << s.spec();
}

TEST(LatLong, HarmonicFortyByFortyMatchesSection10_4) {
  const HarmonicSurface s(0.5);
  const TriMesh m = latlong_mesh(s, 40, 40);
  EXPECT_EQ(m.n_vertices(), 1562u);
  EXPECT_EQ(m.n_faces(), 3120u);
  EXPECT_EQ(m.n_edges(), 4680u);
  expect_valid_closed(m, s, 2);
  EXPECT_EQ(m.valence(VertexHandle(0)), 40u);
  EXPECT_EQ(m.valence(VertexHandle(1561)), 40u);
  EXPECT_EQ(m.point(VertexHandle(0)), Vec3(0, 0, 1));
  // Every face is outward: positive dot of its normal with the exact normal.
  for (auto f : m.faces()) {
    const Vec3 c = (m.point(m.to_vertex_handle(m.halfedge_handle(f))) +
                    m.point(m.from_vertex_handle(m.halfedge_handle(f)))) /
                   2;
    EXPECT_GT(test::face_cross(m, f).dot(s.normal(c)), 0.0);
  }
  // Vertex (i, j) is X(theta_i, phi_j).
  EXPECT_LT(
      (m.point(VertexHandle(1 + 4 * 40 + 7)) - s.parametrization(5 * M_PI / 40, 2 * M_PI * 7 / 40))
          .norm(),
      1e-15);
  const auto [lo, hi] = angle_range_deg(m);
  std::printf(
      "[ record ] harmonic eps=0.5 40x40 lat-long: min angle %.2f deg, max angle %.2f deg\n", lo,
      hi);
  EXPECT_NEAR(lo, 8.7, 0.1);
  EXPECT_NEAR(hi, 98.4, 0.1);
}

TEST(LatLong, SphereAndEllipsoid) {
  const Sphere sphere(1.0);
  const TriMesh m = latlong_mesh(sphere, 40, 40);
  expect_valid_closed(m, sphere, 2);
  const auto [lo, hi] = angle_range_deg(m);
  std::printf("[ record ] unit sphere 40x40 lat-long: min angle %.2f deg, max angle %.2f deg\n", lo,
              hi);
  EXPECT_NEAR(lo, 8.8, 0.1);
  EXPECT_NEAR(hi, 94.5, 0.1);
  const Ellipsoid ell(1, 2, 3);
  const TriMesh e = latlong_mesh(ell, 17, 23);
  EXPECT_EQ(e.n_vertices(), 16u * 23 + 2);
  expect_valid_closed(e, ell, 2);
}

TEST(LatLong, PeersSphere225x448) {
  const Sphere sphere(1.0);
  const TriMesh m = latlong_mesh(sphere, 225, 448);
  EXPECT_EQ(m.n_vertices(), 224u * 448 + 2);
  EXPECT_EQ(m.n_faces(), 2u * 224 * 448);
  EXPECT_TRUE(is_closed_manifold(m));
  EXPECT_EQ(euler_characteristic(m), 2);
  EXPECT_GT(signed_volume(m), 0.0);
}

TEST(LatLong, RejectsTorusAndBadSizes) {
  EXPECT_THROW(latlong_mesh(Torus(), 10, 10), InvalidInput);
  EXPECT_THROW(latlong_mesh(Sphere(), 1, 10), InvalidInput);
  EXPECT_THROW(latlong_mesh(Sphere(), 10, 2), InvalidInput);
}

TEST(Icosphere, CountsAndValidity) {
  for (int level = 0; level <= 4; ++level) {
    const TriMesh m = icosphere(level, 2.0);
    const unsigned p = 1u << (2 * level);
    EXPECT_EQ(m.n_faces(), 20u * p);
    EXPECT_EQ(m.n_vertices(), 10u * p + 2);
    expect_valid_closed(m, Sphere(2.0), 2);
  }
  EXPECT_THROW(icosphere(-1), InvalidInput);
}

TEST(Marching, SphereAndHarmonicAreClosedGenusZero) {
  for (double g : {0.3, 0.2, 0.1}) {
    const Sphere s(1.0);
    expect_valid_closed(marching_mesh(s, g), s, 2);
  }
  const HarmonicSurface h(0.5);
  for (double g : {0.2, 0.1}) expect_valid_closed(marching_mesh(h, g), h, 2);
  EXPECT_THROW(marching_mesh(Sphere(), 0.0), InvalidInput);
}

void check_levels(const ImplicitSurface& s, double g1, int chi) {
  double prev = 0;
  for (int k = 0; k < 3; ++k) {
    const double g = g1 / (1 << k);
    const TriMesh m = marching_mesh(s, g);
    expect_valid_closed(m, s, chi);
    const double h = mean_edge_length(m);
    std::printf(
        "[ record ] %s marching g=%.4g: V=%zu F=%zu mean edge %.5f (%.3f g), min area %.3g\n",
        s.spec().c_str(), g, m.n_vertices(), m.n_faces(), h, h / g, min_face_area(m));
    if (k > 0) {
      EXPECT_GT(prev / h, 1.8);
      EXPECT_LT(prev / h, 2.2);
    }
    prev = h;
  }
}

TEST(Marching, TorusLevelsHalveEdgeLength) { check_levels(Torus(1.0, 0.3), 0.1, 0); }

TEST(Marching, EllipsoidLevelsHalveEdgeLength) { check_levels(Ellipsoid(1, 2, 3), 0.2, 2); }

TEST(Perturb, IsReproducibleAndStaysOnTheSurface) {
  const Ellipsoid s(1, 2, 3);
  const double g = 0.2;
  const TriMesh m = marching_mesh(s, g);
  TriMesh a = m, b = m, c = m;
  perturb(a, s, g, 2012);
  perturb(b, s, g, 2012);
  perturb(c, s, g, 2013);
  bool differs = false;
  for (auto v : a.vertices()) {
    ASSERT_EQ(a.point(v), b.point(v));  // same seed, same points
    differs |= a.point(v) != c.point(v);
  }
  EXPECT_TRUE(differs);
  EXPECT_LT(max_surface_distance(a, s), 1e-12);
  double moved = 0;
  for (auto v : a.vertices()) moved = std::max(moved, (a.point(v) - m.point(v)).norm());
  EXPECT_LE(moved, g * (1 + 1e-9));
  EXPECT_GT(moved, 0.5 * g);
  std::printf(
      "[ record ] ellipsoid(1,2,3) marching g=0.2 perturbed by amplitude g (seed 2012): "
      "%d folded of %zu faces\n",
      count_folds(a), a.n_faces());
}

// docs/ALGORITHMS.md §10.4's folded ellipsoid. The marching-tetrahedra mesh has many tiny triangles
// (mean edge 0.55 g), so amplitude g folds thousands of faces; amplitude 0.01 g gives a count in
// the tens like the paper's 47.
TEST(Perturb, FoldedEllipsoidOfSection10_4) {
  const Ellipsoid s(1, 2, 3);
  const double g = 0.2, amplitude = 0.01 * g;
  const uint32_t seed = 1;
  TriMesh m = marching_mesh(s, g);
  const int folds0 = count_folds(m);
  perturb(m, s, amplitude, seed);
  const int folds = count_folds(m);
  const auto [lo, hi] = angle_range_deg(m);
  std::printf(
      "[ record ] folded ellipsoid: ellipsoid(1,2,3) marching g=0.2 (%zu faces, %d folded), "
      "perturb(amplitude=%.3g, seed=%u): %d folded, angles %.3g..%.4g deg\n",
      m.n_faces(), folds0, amplitude, seed, folds, lo, hi);
  EXPECT_EQ(folds0, 0);
  EXPECT_EQ(folds, 48);  // fixed seed: reproducible (std::mt19937 raw output)
}

}  // namespace
}  // namespace remesh::shapes

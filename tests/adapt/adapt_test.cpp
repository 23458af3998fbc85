// Mesh adaptation (docs/ALGORITHMS.md §6, §12.7): topology invariants, link test, quality after
// adapting to h, and geometric accuracy of coarsening/refining.
#include "core/mesh/attributes.h"
#include "core/adapt/adapt.h"
#include "core/adapt/detail/passes.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>

#include "core/fitting/reconstruction.h"
#include "core/fitting/surface_fitter.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "adapt_support.h"

namespace remesh::adapt {
namespace {

using test_support::euler_characteristic;

/// n_tube x n_ring grid torus (R = 1, r = 0.3); with n_tube = 3 each tube circle is a triangle.
TriMesh grid_torus(int n_tube, int n_ring) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> faces;
  for (int j = 0; j < n_ring; ++j)
    for (int i = 0; i < n_tube; ++i) {
      const double u = 2 * std::numbers::pi * j / n_ring, v = 2 * std::numbers::pi * i / n_tube;
      pts.emplace_back((1 + 0.3 * std::cos(v)) * std::cos(u), (1 + 0.3 * std::cos(v)) * std::sin(u),
                       0.3 * std::sin(v));
    }
  auto id = [&](int i, int j) { return ((j + n_ring) % n_ring) * n_tube + (i + n_tube) % n_tube; };
  for (int j = 0; j < n_ring; ++j)
    for (int i = 0; i < n_tube; ++i) {
      faces.push_back({id(i, j), id(i, j + 1), id(i + 1, j + 1)});
      faces.push_back({id(i, j), id(i + 1, j + 1), id(i + 1, j)});
    }
  return mesh_from_arrays(pts, faces);
}

double max_distance(const TriMesh& mesh, const shapes::ImplicitSurface& s) {
  double d = 0;
  for (VertexHandle v : mesh.vertices())
    d = std::max(d, (s.closest_point(mesh.point(v)) - mesh.point(v)).norm());
  return d;
}

TEST(LinkCondition, RejectsTopologyChangingCollapse) {
  TriMesh mesh = grid_torus(3, 8);
  const AdaptThresholds t = resolve_thresholds({.h = 10.0});  // no length limits in play
  int rejected = 0, accepted = 0;
  for (HalfedgeHandle h : mesh.halfedges()) {
    const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    const bool tube_edge = a.idx() / 3 == b.idx() / 3;  // both on one 3-vertex tube circle
    if (tube_edge) {
      EXPECT_FALSE(link_condition(mesh, h));
      EXPECT_FALSE(detail::collapse_valid(mesh, h, mesh.point(b), t));
      ++rejected;
    } else if (link_condition(mesh, h)) {
      ++accepted;
    }
  }
  EXPECT_EQ(rejected, 2 * 3 * 8);
  EXPECT_GT(accepted, 0);
}

TEST(Adapt, SplitAndCollapsePreserveEulerCharacteristic) {
  const shapes::Torus torus;
  const shapes::Sphere sphere;
  for (const shapes::ImplicitSurface* s : {static_cast<const shapes::ImplicitSurface*>(&torus),
                                          static_cast<const shapes::ImplicitSurface*>(&sphere)}) {
    TriMesh mesh = shapes::marching_mesh(*s, 0.15);
    const int chi = euler_characteristic(mesh);
    const double h0 = quality::mean_edge_length(mesh);
    for (double f : {2.0, 0.5}) {
      const AdaptResult r = adapt(mesh, {.h = f * h0, .degree = 2});
      EXPECT_GT(f > 1 ? r.n_collapses : r.n_splits, 0);
      EXPECT_EQ(euler_characteristic(mesh), chi) << s->spec();
      EXPECT_EQ(quality::count_folded(mesh), 0) << s->spec();
      for (VertexHandle v : mesh.vertices()) ASSERT_FALSE(mesh.is_boundary(v));
    }
  }
}

TEST(Adapt, SinglePassesCountAndKeepManifold) {
  TriMesh mesh = shapes::icosphere(3);
  const int chi = euler_characteristic(mesh);
  const double h0 = quality::mean_edge_length(mesh);
  {
    const auto surface = fitting::make_reconstruction(mesh, fitting::ReconstructionKind::walf);
    const int64_t n = detail::split_pass(mesh, resolve_thresholds({.h = 0.5 * h0}), *surface);
    mesh.garbage_collection();
    EXPECT_GT(n, 0);
    EXPECT_EQ(euler_characteristic(mesh), chi);
  }
  {
    const auto surface = fitting::make_reconstruction(mesh, fitting::ReconstructionKind::walf);
    const auto [n, rej] = detail::contract_pass(mesh, resolve_thresholds({.h = 3.0 * h0}), *surface);
    mesh.garbage_collection();
    EXPECT_GT(n, 0) << "rejected " << rej;
    EXPECT_EQ(euler_characteristic(mesh), chi);
  }
}

// A split's new vertex lies within half the edge's length of the edge's midpoint; a surface
// point beyond that (the mesh has moved away from the reference, as a coarse decimated mesh's
// adapted state did) is refused and the edge stays. Control: on the reference itself every
// long edge is split, near its midpoint.
TEST(Adapt, ASplitPointFarFromItsEdgeIsRefused) {
  const TriMesh sphere = shapes::icosphere(2);
  const auto reference = std::make_shared<const fitting::SurfaceFitter>(sphere, fitting::FitOptions{.degree = 2});
  const auto on_reference = fitting::reference_reconstruction(reference, fitting::ReconstructionKind::walf,
                                                              /*hints=*/false);
  for (const double scale : {1.0, 1.6}) {
    TriMesh mesh = sphere;
    for (VertexHandle v : mesh.vertices()) mesh.set_point(v, scale * mesh.point(v));
    const double h0 = quality::mean_edge_length(mesh);
    const auto surface = on_reference(mesh);
    const int n_before = static_cast<int>(mesh.n_vertices());
    const int64_t n = detail::split_pass(mesh, resolve_thresholds({.h = 0.5 * h0}), *surface);
    if (scale == 1.0) {
      EXPECT_GT(n, 0);
      for (VertexHandle v : mesh.vertices()) EXPECT_NEAR(mesh.point(v).norm(), 1.0, 0.02);
    } else {
      // The reference is 0.6 below the edges, which are 0.5 long: every split point is refused.
      EXPECT_EQ(n, 0);
      EXPECT_EQ(static_cast<int>(mesh.n_vertices()), n_before);
      for (VertexHandle v : mesh.vertices()) EXPECT_GT(mesh.point(v).norm(), 1.5);
    }
  }
}

struct QualityCase {
  const char* name;
  TriMesh mesh;
  double h;
};

void expect_adapted_quality(QualityCase c) {
  TriMesh& mesh = c.mesh;
  const int chi = euler_characteristic(mesh);
  test_support::pipeline_adapt(mesh, c.h, 2, pipeline::Projection::walf, 6);
  int64_t in_band = 0, edges = 0;
  for (EdgeHandle e : mesh.edges()) {
    const double l = mesh.calc_edge_length(e);
    in_band += (l >= 0.7 * c.h && l <= 1.4 * c.h);
    ++edges;
  }
  const double frac = static_cast<double>(in_band) / edges;
  {
    std::array<int, 8> hist{};
    for (EdgeHandle e : mesh.edges())
      ++hist[std::min(7, static_cast<int>(mesh.calc_edge_length(e) / c.h / 0.25))];
    std::printf("[%s] edge/h histogram (0.25 bins):", c.name);
    for (int x : hist) std::printf(" %d", x);
    std::printf("\n");
  }
  const double min_angle = quality::min_angle(mesh) * 180 / std::numbers::pi;
  std::printf("[%s] h=%.4g V=%zu in-band=%.1f%% min angle=%.2f deg folds=%lld\n", c.name, c.h,
              mesh.n_vertices(), 100 * frac, min_angle,
              static_cast<long long>(quality::count_folded(mesh)));
  EXPECT_GE(frac, 0.90) << c.name;
  EXPECT_GE(min_angle, 25.0) << c.name;
  EXPECT_EQ(quality::count_folded(mesh), 0) << c.name;
  EXPECT_EQ(euler_characteristic(mesh), chi) << c.name;
}

TEST(AdaptQuality, Torus) {
  // Start coarser (grid 2h) so adaptation refines to h.
  expect_adapted_quality({"torus", shapes::marching_mesh(shapes::Torus(), 0.16), 0.08});
}

TEST(AdaptQuality, Ellipsoid) {
  expect_adapted_quality({"ellipsoid", shapes::marching_mesh(shapes::Ellipsoid(), 0.4), 0.2});
}

TEST(AdaptQuality, Spot) {
  TriMesh mesh = test_support::read_real_mesh("spot.obj");
  // The adaptation of the shape: spot's texture seams, kept by default and then feature lines
  // that bound the quality (pipeline_real_test), are dropped here.
  drop_vertex_fields(mesh);
  const double h = quality::mean_edge_length(mesh);
  expect_adapted_quality({"spot", std::move(mesh), h});
}

// Coarsening and refining by 4x in triangle count (2x in edge length) keep the vertices on
// the surface to the order of the fit: max distance O(h^(d+1)) for d = 3.
TEST(AdaptAccuracy, EllipsoidCoarsenAndRefineKeepFitOrder) {
  const shapes::Ellipsoid ell;
  const int d = 3;
  for (double factor : {2.0, 0.5}) {
    std::vector<double> hs, errs;
    for (double g : {0.4, 0.2, 0.1}) {
      TriMesh mesh = shapes::marching_mesh(ell, g);
      const double h0 = quality::mean_edge_length(mesh);
      adapt(mesh, {.h = factor * h0, .degree = d});
      hs.push_back(h0);
      errs.push_back(max_distance(mesh, ell));
    }
    for (size_t k = 1; k < hs.size(); ++k) {
      const double order = std::log(errs[k - 1] / errs[k]) / std::log(hs[k - 1] / hs[k]);
      std::printf("[%s x%.1f] h0 %.4f -> %.4f: ref_dist_max %.3e -> %.3e, order %.2f\n",
                  factor > 1 ? "coarsen" : "refine", factor, hs[k - 1], hs[k], errs[k - 1],
                  errs[k], order);
      if (k + 1 == hs.size()) {
        EXPECT_GE(order, d + 0.5) << "factor " << factor;
      }
    }
  }
}

}  // namespace
}  // namespace remesh::adapt

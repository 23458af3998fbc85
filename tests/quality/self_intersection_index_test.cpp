// SelfIntersectionIndex and the whole-mesh counts (core/quality/self_intersection.h) against
// brute force on folded, moved and interpenetrating meshes.
#include "core/quality/self_intersection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "core/util/parallel.h"

namespace remesh {
namespace {

using quality::TriangleRef;
using quality::triangles_intersect;

TriangleRef tri(const Vec3& a, const Vec3& b, const Vec3& c) { return TriangleRef{{a, b, c}, {-1, -1, -1}}; }

// ---- Meshes ----

quality::FacePairs brute_force_pairs(const TriMesh& mesh) {
  quality::FacePairs out;
  std::vector<TriangleRef> tris;
  for (auto f : mesh.faces()) tris.push_back(quality::face_triangle(mesh, f));
  for (size_t i = 0; i < tris.size(); ++i)
    for (size_t j = i + 1; j < tris.size(); ++j)
      if (triangles_intersect(tris[i], tris[j]))
        out.emplace_back(FaceHandle(static_cast<int>(i)), FaceHandle(static_cast<int>(j)));
  return out;
}

// Every vertex moved by up to `amplitude` in a random direction, then (grid > 0) rounded to
// multiples of `grid`, which makes many exactly coplanar, collinear and touching faces.
TriMesh jittered(TriMesh mesh, double amplitude, double grid, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (auto v : mesh.vertices()) {
    Vec3 p = mesh.point(v) + amplitude * Vec3(u(rng), u(rng), u(rng));
    if (grid > 0)
      for (int k = 0; k < 3; ++k) p[k] = grid * std::round(p[k] / grid);
    mesh.point(v) = p;
  }
  return mesh;
}

TEST(SelfIntersection, CleanClosedMeshesHaveNone) {
  EXPECT_EQ(quality::count_self_intersections(shapes::icosphere(3)), 0);
  EXPECT_EQ(quality::count_self_intersections(shapes::latlong_mesh(shapes::Sphere(1.0), 40, 40)), 0);
  EXPECT_EQ(quality::count_self_intersections(shapes::latlong_mesh(shapes::Ellipsoid(1, 2, 3), 30, 50)), 0);
  const TriMesh torus = shapes::marching_mesh(shapes::Torus(1.0, 0.3), 0.1);
  ASSERT_GT(torus.n_faces(), 1000u);
  EXPECT_EQ(quality::count_self_intersections(torus), 0);
}

TEST(SelfIntersection, MatchesBruteForceOnFoldedMeshes) {
  const TriMesh base = shapes::icosphere(2);  // 320 faces, edges about 0.3
  int64_t total = 0;
  for (uint32_t seed = 1; seed <= 12; ++seed) {
    const double amplitude = 0.05 * seed;
    const double grid = seed % 3 == 0 ? 0.125 : (seed % 3 == 1 ? 0.0 : 0.0625);
    const TriMesh m = jittered(base, amplitude, grid, seed);
    const auto expected = brute_force_pairs(m);
    EXPECT_EQ(quality::self_intersecting_pairs(m, 1), expected) << "seed " << seed;
    EXPECT_EQ(quality::self_intersecting_pairs(m, 3), expected) << "seed " << seed;
    EXPECT_EQ(quality::count_self_intersections(m), static_cast<int64_t>(expected.size()));
    total += static_cast<int64_t>(expected.size());
    // Per-face queries agree with the pair list.
    const quality::SelfIntersectionIndex index(m);
    std::vector<bool> involved(m.n_faces(), false);
    for (const auto& [f, g] : expected) involved[f.idx()] = involved[g.idx()] = true;
    for (auto f : m.faces()) {
      ASSERT_EQ(index.face_intersects_any(f), involved[f.idx()]) << "seed " << seed;
      const auto hits = index.intersecting_faces(index.triangle(f), std::vector<FaceHandle>{f});
      ASSERT_EQ(hits.empty(), !involved[f.idx()]);
    }
  }
  EXPECT_GT(total, 200) << "the perturbations no longer fold the sphere";
}

// An index refitted to moved vertices answers as one built on them: from a clean sphere to
// folded ones and back, each time against brute force.
TEST(SelfIntersection, RefittedIndexMatchesBruteForce) {
  const TriMesh base = shapes::icosphere(2);
  quality::SelfIntersectionIndex index(base);
  int64_t total = 0;
  for (uint32_t seed = 1; seed <= 8; ++seed) {
    const TriMesh m = seed == 8 ? base : jittered(base, 0.06 * seed, seed % 2 ? 0.0 : 0.125, seed);
    index.refit(m);
    const auto expected = brute_force_pairs(m);
    EXPECT_EQ(index.pairs(1), expected) << "seed " << seed;
    EXPECT_EQ(index.pairs(2), expected) << "seed " << seed;
    for (auto f : m.faces())
      ASSERT_EQ(index.face_intersects_any(f),
                std::any_of(expected.begin(), expected.end(),
                            [&](const auto& p) { return p.first == f || p.second == f; }))
          << "seed " << seed;
    total += static_cast<int64_t>(expected.size());
  }
  EXPECT_GT(total, 100) << "the perturbations no longer fold the sphere";
  EXPECT_TRUE(index.pairs().empty());  // back at the clean sphere
}

// refit_pairs keeps the pairs of faces that did not move and tests only the moved ones again:
// after each of 60 rounds that move a vertex and its ring neighbours (far enough to fold,
// sometimes onto the 1/8 grid, sometimes back), it agrees with brute force on 1 and 3
// threads, pairs between two moved faces included; a whole-mesh move takes the full join.
TEST(SelfIntersection, RefitPairsAfterLocalMovesMatchBruteForce) {
  TriMesh m = jittered(shapes::icosphere(2), 0.1, 0.0, 3);
  quality::SelfIntersectionIndex one(m), three(m);
  EXPECT_EQ(one.refit_pairs(m, 1), brute_force_pairs(m));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(m.n_vertices()) - 1);
  const TriMesh start = m;
  int64_t changed = 0;
  quality::FacePairs last = brute_force_pairs(m);
  for (int round = 0; round < 60; ++round) {
    const VertexHandle v(pick(rng));
    std::vector<VertexHandle> moved{v};
    if (round % 2 == 0)
      for (auto w : m.vv_range(v)) moved.push_back(w);
    for (auto w : moved) {
      Vec3 p = round % 10 == 9 ? start.point(w) : m.point(w) + 0.25 * Vec3(u(rng), u(rng), u(rng));
      if (round % 3 == 0)
        for (int k = 0; k < 3; ++k) p[k] = 0.125 * std::round(p[k] / 0.125);
      m.point(w) = p;
    }
    const auto expected = brute_force_pairs(m);
    ASSERT_EQ(one.refit_pairs(m, 1), expected) << "round " << round;
    ASSERT_EQ(three.refit_pairs(m, 3), expected) << "round " << round;
    changed += expected != last;
    last = expected;
  }
  EXPECT_GT(changed, 30) << "the moves no longer change the pairs";
  m = jittered(m, 0.2, 0.0, 9);
  EXPECT_EQ(one.refit_pairs(m), brute_force_pairs(m));
}

// Power-of-two scalings are exact, and so are the predicates: the same pairs at every scale,
// on a mesh full of coplanar, collinear and touching faces (an absolute epsilon would not be).
TEST(SelfIntersection, PairsAreScaleInvariant) {
  const TriMesh base = jittered(shapes::icosphere(2), 0.3, 0.125, 5);
  const auto expected = quality::self_intersecting_pairs(base);
  ASSERT_GT(expected.size(), 20u);
  for (const double s : {0x1p-150, 0x1p-30, 0x1p30, 0x1p150}) {
    TriMesh m = base;
    for (auto v : m.vertices()) m.point(v) *= s;
    EXPECT_EQ(quality::self_intersecting_pairs(m), expected) << "scale " << s;
  }
}

TriMesh merged(const TriMesh& a, const TriMesh& b) {
  MeshArrays x = mesh_to_arrays(a);
  const MeshArrays y = mesh_to_arrays(b);
  const int offset = static_cast<int>(x.points.size());
  x.points.insert(x.points.end(), y.points.begin(), y.points.end());
  for (auto f : y.faces) x.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  return mesh_from_arrays(x.points, x.faces);
}

TEST(SelfIntersection, InterpenetratingSpheres) {
  TriMesh b = shapes::icosphere(3, 0.8);
  for (auto v : b.vertices()) b.point(v) += Vec3(1.1, 0.2, 0.1);
  const TriMesh m = merged(shapes::icosphere(3), b);
  const auto expected = brute_force_pairs(m);
  const int64_t count = quality::count_self_intersections(m);
  EXPECT_GT(count, 50);
  EXPECT_EQ(count, static_cast<int64_t>(expected.size()));
  EXPECT_EQ(quality::self_intersecting_pairs(m, 2), expected);
  // Every pair joins the two spheres.
  const int first_b = static_cast<int>(shapes::icosphere(3).n_faces());
  for (const auto& [f, g] : expected) EXPECT_TRUE(f.idx() < first_b && g.idx() >= first_b);
  // Deleted faces are left out: without the second sphere's faces nothing intersects.
  TriMesh d = m;
  for (auto f : d.faces())
    if (f.idx() >= first_b) d.delete_face(f, false);
  EXPECT_EQ(quality::count_self_intersections(d), 0);
  EXPECT_FALSE(quality::SelfIntersectionIndex(d).face_intersects_any(FaceHandle(first_b)));
  // Moved apart they touch nowhere.
  TriMesh c = b;
  for (auto v : c.vertices()) c.point(v) += Vec3(3, 0, 0);
  EXPECT_EQ(quality::count_self_intersections(merged(shapes::icosphere(3), c)), 0);
}

// Over 16k faces the hierarchy's top levels are built as parallel tasks: the index built on 1,
// 2 and 3 threads gives the same pairs as a box-filtered brute force (the pairs between two
// interpenetrating spheres, 20,480 + 5,120 faces), and the same answers to face queries.
TEST(SelfIntersection, LargeIndexIsTheSameOnEveryThreadCount) {
  TriMesh b = shapes::icosphere(4, 0.8);
  for (auto v : b.vertices()) b.point(v) += Vec3(1.1, 0.2, 0.1);
  const TriMesh a = shapes::icosphere(5);
  const TriMesh m = merged(a, b);
  ASSERT_GT(m.n_faces(), 16384u);
  const int first_b = static_cast<int>(a.n_faces());
  // Each sphere alone is clean (CleanClosedMeshesHaveNone): only cross pairs, box-filtered.
  quality::FacePairs expected;
  std::vector<TriangleRef> tris;
  for (auto f : m.faces()) tris.push_back(quality::face_triangle(m, f));
  auto lo = [](const TriangleRef& t) { return t.points[0].cwiseMin(t.points[1]).cwiseMin(t.points[2]); };
  auto hi = [](const TriangleRef& t) { return t.points[0].cwiseMax(t.points[1]).cwiseMax(t.points[2]); };
  for (int i = 0; i < first_b; ++i)
    for (int j = first_b; j < static_cast<int>(tris.size()); ++j) {
      const auto& s = tris[static_cast<size_t>(i)];
      const auto& t = tris[static_cast<size_t>(j)];
      if ((hi(s).array() < lo(t).array()).any() || (hi(t).array() < lo(s).array()).any()) continue;
      if (triangles_intersect(s, t)) expected.emplace_back(FaceHandle(i), FaceHandle(j));
    }
  ASSERT_GT(expected.size(), 200u);
  for (const int threads : {1, 2, 3}) {
    const DefaultThreads scope(threads);
    const quality::SelfIntersectionIndex index(m);
    EXPECT_EQ(index.pairs(threads), expected) << threads << " threads";
    for (const auto& [f, g] : expected) {
      ASSERT_TRUE(index.face_intersects_any(f)) << threads << " threads, face " << f.idx();
      ASSERT_TRUE(index.face_intersects_any(g)) << threads << " threads, face " << g.idx();
    }
  }
}

TEST(SelfIntersection, IndexQueriesWithForeignTriangles) {
  const TriMesh m = shapes::icosphere(2);
  const quality::SelfIntersectionIndex index(m);
  // A triangle through the sphere's centre cuts it; a small one inside touches nothing.
  const auto cut = tri(Vec3(-2, -0.1, 0), Vec3(2, -0.1, 0), Vec3(0, 2, 0.05));
  EXPECT_TRUE(index.intersects_any(cut));
  EXPECT_GT(index.intersecting_faces(cut).size(), 4u);
  EXPECT_FALSE(index.intersects_any(tri(Vec3(0, 0, 0), Vec3(0.1, 0, 0), Vec3(0, 0.1, 0))));
  // Ignoring every face it cuts leaves none.
  const auto hits = index.intersecting_faces(cut);
  EXPECT_FALSE(index.intersects_any(cut, hits));
  // A face's own triangle with its vertex indices meets only itself (same three vertices).
  const FaceHandle f(17);
  EXPECT_EQ(index.intersecting_faces(index.triangle(f)), std::vector<FaceHandle>{f});
  EXPECT_FALSE(index.faces_intersect_any(std::vector<FaceHandle>{FaceHandle(0), FaceHandle(5)}));
}

// Timing and counts for the record (not asserted: they depend on the machine and build).
TEST(SelfIntersection, RecordTimesAndCounts) {
  auto timed = [](const std::string& name, const TriMesh& m) {
    const auto t0 = std::chrono::steady_clock::now();
    const int64_t n = quality::count_self_intersections(m);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[ record ] self-intersections %s: %zu faces, %lld pairs, %.3f s\n", name.c_str(),
                m.n_faces(), static_cast<long long>(n), s);
    return n;
  };
  EXPECT_EQ(timed("latlong sphere 225x224", shapes::latlong_mesh(shapes::Sphere(1.0), 225, 224)), 0);
  for (const char* name : {"spot", "stanford-bunny", "fandisk", "teapot", "suzanne", "beetle-alt"})
    timed(name, io::read_mesh_file(std::string(REMESH_REAL_DATA) + "/" + name + ".obj"));
}

}  // namespace
}  // namespace remesh

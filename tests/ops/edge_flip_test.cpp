// docs/ALGORITHMS.md §12 item 6: flip validity and criteria; §5.3 passes.
#include "core/ops/edge_flip.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/quality/quality.h"
#include "core/quality/self_intersection.h"
#include "core/shapes/generators.h"
#include "tests/optimize/planar_meshes.h"

namespace remesh::ops {
namespace {

TriMesh octahedron() {
  std::vector<Vec3> p = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<int, 3>> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return mesh_from_arrays(p, f);
}

EdgeHandle edge_between(const TriMesh& m, int a, int b) {
  for (auto h : m.voh_range(VertexHandle(a)))
    if (m.to_vertex_handle(h).idx() == b) return m.edge_handle(h);
  return EdgeHandle();
}

struct QuadIds {
  int a, b, c, d;
};
QuadIds quad_ids(const TriMesh& m, EdgeHandle e) {
  const auto h = m.halfedge_handle(e, 0), o = m.halfedge_handle(e, 1);
  return {m.from_vertex_handle(h).idx(), m.to_vertex_handle(h).idx(),
          m.to_vertex_handle(m.next_halfedge_handle(h)).idx(),
          m.to_vertex_handle(m.next_halfedge_handle(o)).idx()};
}

TEST(EdgeFlip, RejectsExistingEdge) {
  auto m = octahedron();
  // Flip 0-2 by hand so that 4-5 exists; then 1-3 (opposite vertices 4, 5) must be refused.
  m.flip(edge_between(m, 0, 2));
  const auto e = edge_between(m, 1, 3);
  ASSERT_TRUE(e.is_valid());
  const auto q = quad_ids(m, e);
  ASSERT_TRUE((q.c == 4 && q.d == 5) || (q.c == 5 && q.d == 4));
  EXPECT_GT(m.valence(VertexHandle(1)), 3u);
  EXPECT_GT(m.valence(VertexHandle(3)), 3u);
  EXPECT_FALSE(is_flip_valid(m, e));
}

TEST(EdgeFlip, RejectsConcaveQuadAndBoundaryEdges) {
  auto m = testing_meshes::jittered_grid(4, 0.0);
  // Diagonal (1,1)-(2,2): a = 6, b = 12, c = 7, d = 11 (grid ids j*5+i).
  const auto e = edge_between(m, 6, 12);
  ASSERT_TRUE(e.is_valid());
  EXPECT_TRUE(is_flip_valid(m, e));
  // Pull b into the triangle (a, c, d): the quad a, d, b, c becomes concave at b.
  m.set_point(VertexHandle(12), Vec3(1.3, 1.3, 0));
  EXPECT_FALSE(is_flip_valid(m, e));
  // Boundary edges never flip; a policy can forbid any edge.
  const auto be = edge_between(m, 0, 1);
  ASSERT_TRUE(m.is_boundary(be));
  EXPECT_FALSE(is_flip_valid(m, be));
  auto m2 = testing_meshes::jittered_grid(4, 0.0);
  const auto e2 = edge_between(m2, 6, 12);
  EXPECT_FALSE(is_flip_valid(m2, e2, {.may_flip = [](EdgeHandle) { return false; }}));
}

// Rule 5: a new triangle of three boundary vertices must not have a larger angle than both
// old triangles (it could never be smoothed). 5x5 grid without its face (8, 9, 14), so
// vertex 8 (3, 1) is on the boundary and 7 (2, 1) is not; edge a-b = 2-7 (vertical, from the
// bottom border) has opposite vertices 1 (1, 0) and 8, both on the boundary: the flip would
// make the all-boundary triangle (8, 1, 2) with 135 degrees at 2, from two right triangles.
TEST(EdgeFlip, RejectsWorseTrianglesOfBoundaryVertices) {
  auto m = testing_meshes::jittered_grid(4, 0.0);
  for (FaceHandle f : m.faces()) {
    int hits = 0;
    for (VertexHandle v : m.fv_range(f)) hits += v.idx() == 8 || v.idx() == 9 || v.idx() == 14;
    if (hits == 3) m.delete_face(f, false);
  }
  m.garbage_collection();
  ASSERT_EQ(m.n_faces(), 31u);
  ASSERT_FALSE(m.is_boundary(VertexHandle(7)));
  const auto e = edge_between(m, 2, 7);
  ASSERT_TRUE(e.is_valid());
  const auto q = quad_ids(m, e);
  ASSERT_TRUE((q.c == 1 && q.d == 8) || (q.c == 8 && q.d == 1));
  ASSERT_TRUE(m.is_boundary(VertexHandle(1)) && m.is_boundary(VertexHandle(2)) &&
              m.is_boundary(VertexHandle(8)));
  EXPECT_FALSE(is_flip_valid(m, e));
  // The same flip with vertex 2 lowered to (2, -1): the new triangle (8, 1, 2) has at most
  // 72 degrees, less than the old ones' 90, so it is allowed.
  m.set_point(VertexHandle(2), Vec3(2, -1, 0));
  EXPECT_TRUE(is_flip_valid(m, e));
}

// Each criterion strictly decreases its own measure, measured on the mesh after the flip.
TEST(EdgeFlip, EachCriterionStrictlyDecreasesItsMeasure) {
  for (auto crit : {FlipCriterion::valence, FlipCriterion::energy, FlipCriterion::angle}) {
    auto m = testing_meshes::jittered_grid(10, 0.3, 5, /*alternate=*/true);
    int checked = 0;
    for (auto e : m.edges()) {
      if (!is_flip_valid(m, e) || !flip_improves(m, e, crit)) continue;
      const auto before = flip_measure(m, e, crit);
      TriMesh copy = m;
      copy.flip(e);
      // After the flip the same edge handle is c-d; flipping it back restores a-b, so the
      // measure of the flipped edge "before" equals the old "after".
      const auto after = flip_measure(copy, e, crit);
      EXPECT_NEAR(after.before, before.after, 1e-12);
      EXPECT_TRUE(before.after < before.before ||
                  (crit == FlipCriterion::valence && before.after == before.before &&
                   before.after2 < before.before2));
      if (crit != FlipCriterion::valence) {
        EXPECT_LT(after.before, before.before);
      }
      ++checked;
    }
    EXPECT_GT(checked, 5);
  }
}

TEST(EdgeFlip, PassesTerminateAndImprove) {
  auto m = testing_meshes::jittered_grid(12, 0.3, 9, /*alternate=*/true);
  auto irregular = [](const TriMesh& mesh) {  // interior vertices with valence outside 5..7
    int n = 0;
    for (auto v : mesh.vertices())
      if (!mesh.is_boundary(v) && (mesh.valence(v) < 5 || mesh.valence(v) > 7)) ++n;
    return n;
  };
  const auto q0 = quality::quality_report(m);
  const int irregular_before = irregular(m);
  const auto rv = flip_pass(m, {.criterion = FlipCriterion::valence});
  const int irregular_after = irregular(m);
  const auto q1 = quality::quality_report(m);
  const auto re = flip_pass(m, {.criterion = FlipCriterion::energy});
  const auto q2 = quality::quality_report(m);
  // After the energy pass no valid edge improves the energy any more.
  for (auto e : m.edges()) EXPECT_FALSE(is_flip_valid(m, e) && flip_improves(m, e, FlipCriterion::energy));
  const auto ra = flip_pass(m, {.criterion = FlipCriterion::angle});
  std::printf("valence flips %lld (%d passes): valence %d..%d -> %d..%d, irregular %d -> %d\n",
              static_cast<long long>(rv.flips), rv.passes, q0.valence_min, q0.valence_max,
              q1.valence_min, q1.valence_max, irregular_before, irregular_after);
  std::printf("energy flips %lld: E %.3f -> %.3f; angle flips %lld\n",
              static_cast<long long>(re.flips), q1.energy, q2.energy,
              static_cast<long long>(ra.flips));
  EXPECT_GT(rv.flips, 0);
  EXPECT_FALSE(rv.capped);
  EXPECT_LT(irregular_after, irregular_before / 4);
  EXPECT_LE(q2.energy, q1.energy);
  EXPECT_EQ(q2.folded, 0);
  EXPECT_EQ(m.n_vertices(), static_cast<size_t>(13 * 13));
  EXPECT_EQ(m.n_faces(), static_cast<size_t>(2 * 12 * 12));
}

// The intersection guard of a pass [ours] against the exact whole-mesh count: two noisy
// shells 0.5 % of a radius apart (an icosphere inside a copy scaled by 1.005, vertices moved
// by up to 0.057 (0.38 of an edge of 0.15) before going back to their sphere, then radially by
// up to 0.1 %), flipped by each criterion, never gain an intersecting pair, where unguarded
// passes do. (The refused-flip case below is too rare to show here: 200 seeds did not.)
TEST(EdgeFlip, GuardedPassesAddNoIntersectionBetweenCloseShells) {
  int64_t unguarded_added = 0;
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    TriMesh m = shapes::icosphere(3);
    const auto nv = static_cast<int>(m.n_vertices());
    std::vector<Vec3> p;
    std::vector<std::array<int, 3>> f;
    for (int shell = 0; shell < 2; ++shell) {
      const double r = shell == 0 ? 1.0 : 1.005;
      for (auto v : m.vertices()) p.push_back(r * m.point(v));
      for (auto fh : m.faces()) {
        std::array<int, 3> t{};
        int k = 0;
        for (auto v : m.fv_range(fh)) t[static_cast<size_t>(k++)] = v.idx() + shell * nv;
        f.push_back(t);
      }
    }
    // Noise fixed per seed: up to 0.033 a coordinate, back onto the sphere.
    uint32_t s = seed * 2654435761u;
    auto rnd = [&] {
      s = s * 1664525u + 1013904223u;
      return (s >> 8) / double(1 << 24) - 0.5;
    };
    for (auto& x : p) {
      const double r = x.norm();
      x = r * (x + Vec3(rnd(), rnd(), rnd()) * 0.066).normalized();
      x *= 1 + 0.002 * rnd();
    }
    TriMesh shells = mesh_from_arrays(p, f);
    const int64_t before = quality::count_self_intersections(shells);
    for (FlipCriterion c : {FlipCriterion::energy, FlipCriterion::angle, FlipCriterion::valence}) {
      TriMesh q = shells;
      const auto r = flip_pass(q, {.criterion = c});
      TriMesh unguarded = shells;
      flip_pass(unguarded, {.criterion = c, .guard_intersections = false});
      const int64_t after = quality::count_self_intersections(q);
      unguarded_added += quality::count_self_intersections(unguarded) > before;
      EXPECT_LE(after, before) << "seed " << seed << ", criterion " << static_cast<int>(c)
                               << ", " << r.flips << " flips";
    }
  }
  // The case is one where unguarded passes do make intersections.
  EXPECT_GT(unguarded_added, 0);
}


// A refused flip, then a query where it was. Quad A B C D (diagonal A-B, 4 long; C-D 1.2) is a
// ridge whose flip would pierce a small upright triangle below C-D: refused. Quad E F G H
// (diagonal E-F, 3 long) lies below the side A B D (y < 0), and its flip to G-H would make two
// triangles through A B D where one of its old triangles crosses it: 1 pair -> 2, refused.
// The first refusal leaves face A B D at the handle of A B C (two flips exchange the faces'
// triangles): a guard that kept its old entry (the box of A B C, y >= 0) missed it and let
// the second flip add a pair (5 -> 6 here).
TEST(EdgeFlip, GuardedPassSeesTheFacesOfARefusedFlip) {
  const std::vector<Vec3> p = {
      {0, 0, 0}, {4, 0, 0}, {2, 0.6, 0.5}, {2, -0.6, 0.5},                    // 0-3: A B C D
      {1.5, -0.02, 0.1}, {1.5, 0.02, 0.1}, {1.5, 0, 0.6},                     // 4-6: upright
      {0.5, -0.3, 0.6}, {3.5, -0.3, 0.6}, {2, -0.4, 0.65}, {2, -0.2, -0.15},  // 7-10: E F G H
      {-1, 0, 0}, {5, 0, 0}, {-0.5, -0.3, 0.6}, {4.5, -0.3, 0.6}};  // 11-14: valence 4 at A B E F
  const std::vector<std::array<int, 3>> f = {
      {0, 1, 2}, {1, 0, 3}, {0, 2, 11}, {3, 0, 11}, {2, 1, 12}, {1, 3, 12},  // around A-B
      {4, 5, 6},
      {7, 8, 9}, {8, 7, 10}, {7, 9, 13}, {10, 7, 13}, {9, 8, 14}, {8, 10, 14}};  // around E-F
  const TriMesh input = mesh_from_arrays(p, f);
  const int64_t before = quality::count_self_intersections(input);
  for (FlipCriterion c : {FlipCriterion::energy, FlipCriterion::angle}) {
    TriMesh unguarded = input;
    flip_pass(unguarded, {.criterion = c, .guard_intersections = false});
    EXPECT_GT(quality::count_self_intersections(unguarded), before) << "the flips must matter";
    TriMesh m = input;
    flip_pass(m, {.criterion = c});
    EXPECT_LE(quality::count_self_intersections(m), before) << "criterion " << static_cast<int>(c);
  }
}
}  // namespace
}  // namespace remesh::ops

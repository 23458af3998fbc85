// The local-operation guard (core/quality/intersection_guard.h) against the whole-mesh count:
// on an icosphere, a vertex pushed through the opposite side makes its fan intersect the
// faces there, and the guard, asked with the fan's faces as replaced, says so exactly when
// count_self_intersections grows; fold_change counts the fold a vertex pushed inward makes.
#include "core/quality/intersection_guard.h"

#include <gtest/gtest.h>

#include <array>
#include <vector>

#include "core/quality/quality.h"
#include "core/quality/self_intersection.h"
#include "core/shapes/generators.h"

namespace remesh::quality {
namespace {

/// The fan of v with v at p, as TriangleRefs, and the faces it replaces.
void fan_at(const TriMesh& m, VertexHandle v, const Vec3& p, std::vector<TriangleRef>& made,
            std::vector<FaceHandle>& replaced) {
  made.clear();
  replaced.clear();
  for (FaceHandle f : m.vf_range(v)) {
    TriangleRef t = face_triangle(m, f);
    for (int k = 0; k < 3; ++k)
      if (t.vertices[k] == v.idx()) t.points[k] = p;
    made.push_back(t);
    replaced.push_back(f);
  }
}

TEST(IntersectionGuard, AgreesWithTheWholeMeshCount) {
  TriMesh m = shapes::icosphere(3);
  ASSERT_EQ(count_self_intersections(m), 0);
  const IntersectionGuard guard(m);
  const VertexHandle v(0);
  const Vec3 x = m.point(v);
  std::vector<TriangleRef> made;
  std::vector<FaceHandle> replaced;
  int moves = 0, through = 0;
  for (double s : {1.05, 0.9, 0.5, 0.0, -0.5, -0.95, -1.2, -2.0}) {
    fan_at(m, v, s * x, made, replaced);
    const bool guarded = guard.intersects(made, replaced);
    const bool adds = guard.adds_intersections(made, replaced);
    TriMesh moved = m;
    moved.set_point(v, s * x);
    const int64_t pairs = count_self_intersections(moved);
    EXPECT_EQ(guarded, pairs > 0) << "scale " << s;
    EXPECT_EQ(adds, pairs > 0) << "scale " << s;
    ++moves;
    through += pairs > 0;
  }
  EXPECT_EQ(moves, 8);
  EXPECT_GE(through, 2);       // pushed through the far side
  EXPECT_LT(through, moves);   // and not for small moves
}

TEST(IntersectionGuard, WhereTheMeshIntersectsAMoveMayKeepItsPairsButNotAddOne) {
  // Two icospheres, the second shifted by 0.8 radius: they cross along a circle. Vertex moves
  // all over both (on the circle's faces and far from it, out, in and through): the guard
  // says a move adds pairs exactly when the whole-mesh count grows.
  const TriMesh a = shapes::icosphere(2);
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  for (int copy = 0; copy < 2; ++copy) {
    const int base = static_cast<int>(pts.size());
    for (VertexHandle v : a.vertices()) pts.push_back(a.point(v) + Vec3(0.8 * copy, 0, 0));
    for (FaceHandle f : a.faces()) {
      std::array<int, 3> t;
      int k = 0;
      for (VertexHandle v : a.fv_range(f)) t[k++] = base + v.idx();
      tris.push_back(t);
    }
  }
  const TriMesh m = mesh_from_arrays(pts, tris);
  const int64_t before = count_self_intersections(m);
  ASSERT_GT(before, 0);
  const IntersectionGuard guard(m);
  std::vector<TriangleRef> made;
  std::vector<FaceHandle> replaced;
  int kept = 0, added = 0;
  for (VertexHandle v : m.vertices()) {
    if (v.idx() % 3 != 0) continue;
    const Vec3 centre = v.idx() < static_cast<int>(a.n_vertices()) ? Vec3(0, 0, 0) : Vec3(0.8, 0, 0);
    for (double s : {1.03, 0.97, 0.7, -0.5}) {
      const Vec3 p = centre + s * (m.point(v) - centre);
      fan_at(m, v, p, made, replaced);
      TriMesh moved = m;
      moved.set_point(v, p);
      const int64_t after = count_self_intersections(moved);
      EXPECT_EQ(guard.adds_intersections(made, replaced), after > before)
          << "vertex " << v.idx() << ", scale " << s << ": " << before << " -> " << after;
      added += after > before;
      kept += after <= before && guard.intersects(made, replaced);
    }
  }
  EXPECT_GT(added, 0);
  EXPECT_GT(kept, 0);  // moves whose fan still crosses the other sphere, with no pair added
}

TEST(IntersectionGuard, FollowsUpdatedFaces) {
  TriMesh m = shapes::icosphere(2);
  IntersectionGuard guard(m);
  const VertexHandle v(0), w(5);
  // Move w far through the sphere and tell the guard; a small move of v must then see it if
  // the fans meet, and the guard must agree with the whole-mesh count after both moves.
  m.set_point(w, -0.9 * m.point(w));
  std::vector<FaceHandle> moved(m.vf_range(w).begin(), m.vf_range(w).end());
  guard.update(moved);
  std::vector<TriangleRef> made;
  std::vector<FaceHandle> replaced;
  fan_at(m, v, 1.01 * m.point(v), made, replaced);
  TriMesh both = m;
  both.set_point(v, 1.01 * m.point(v));
  const int64_t with_v = count_self_intersections(both);
  const int64_t without_v = count_self_intersections(m);
  EXPECT_EQ(guard.adds_intersections(made, replaced), with_v > without_v);
}

// The grid is a choice of speed, never of answer: from cells so small that the dense grid
// is coarsened to fit and faces span over 512 cells, to one cell for everything, the guard
// agrees with the whole-mesh count. Moves inside the grid, and moves of fans that lie wholly
// outside the grid's box after a cap of the sphere was carried out of it (the cap's faces are
// then found only among the updated ones).
TEST(IntersectionGuard, SameAnswersForAnyCellAndFacesUpdatedOutsideTheGrid) {
  const TriMesh base = shapes::icosphere(3);
  const Vec3 shift(5, 0, 0);
  auto in_cap = [&](VertexHandle v) { return base.point(v).x() > 0.3; };
  for (const double cell : {1e-5, 0.01, 0.1, 0.5, 10.0}) {
    TriMesh m = base;
    IntersectionGuard guard(m, cell);
    std::vector<FaceHandle> changed;
    for (VertexHandle v : m.vertices())
      if (in_cap(v)) m.set_point(v, base.point(v) + shift);
    for (FaceHandle f : m.faces())
      for (VertexHandle v : m.fv_range(f))
        if (in_cap(v)) {
          changed.push_back(f);
          break;
        }
    guard.update(changed);
    const int64_t before = count_self_intersections(m);
    std::vector<TriangleRef> made;
    std::vector<FaceHandle> replaced;
    int added = 0, moves = 0, outside = 0;
    for (VertexHandle v : m.vertices()) {
      if (v.idx() % 11 != 0) continue;
      bool fan_in_cap = in_cap(v);
      for (VertexHandle u : m.vv_range(v)) fan_in_cap = fan_in_cap && in_cap(u);
      const Vec3 centre = fan_in_cap ? shift : Vec3::Zero();
      if (!fan_in_cap && in_cap(v)) continue;  // a stretched fan: neither inside nor outside
      // A fan in the cap also goes across it, just outside the cap vertex farthest from v:
      // its triangles, chords of the sphere, come out through the faces there.
      Vec3 far = m.point(v);
      for (VertexHandle u : m.vertices())
        if (in_cap(u) && (m.point(u) - m.point(v)).norm() > (far - m.point(v)).norm()) far = m.point(u);
      std::vector<Vec3> targets;
      for (const double scale : {1.02, 0.6, -0.8}) targets.push_back(centre + scale * (m.point(v) - centre));
      if (fan_in_cap) targets.push_back(centre + 1.05 * (far - centre));
      for (const Vec3& p : targets) {
        fan_at(m, v, p, made, replaced);
        TriMesh moved = m;
        moved.set_point(v, p);
        const int64_t after = count_self_intersections(moved);
        EXPECT_EQ(guard.adds_intersections(made, replaced), after > before)
            << "cell " << cell << ", vertex " << v.idx() << " to " << p.transpose() << ": "
            << before << " -> " << after;
        added += after > before;
        outside += fan_in_cap && after > before;
        ++moves;
      }
    }
    EXPECT_GT(outside, 0) << "cell " << cell;  // fans outside the grid that do add pairs
    EXPECT_LT(added, moves) << "cell " << cell;
  }
}

// Far from the origin in units of the cell (a sphere of radius 1e20 with cells of 1e-5: cell
// indices near 1e25, beyond any integer) the grid is coarsened until its indices fit, with the
// same answers.
TEST(IntersectionGuard, CellIndicesBeyondIntegersAreCoarsened) {
  TriMesh m = shapes::icosphere(2);
  for (auto v : m.vertices()) m.set_point(v, 1e20 * m.point(v));
  const VertexHandle v(0);
  const Vec3 x = m.point(v);
  std::vector<TriangleRef> made;
  std::vector<FaceHandle> replaced;
  for (const double cell : {1e-5, 0.0}) {
    const IntersectionGuard guard(m, cell);
    int through = 0;
    for (const double s : {1.05, 0.5, -0.5, -2.0}) {
      fan_at(m, v, s * x, made, replaced);
      TriMesh moved = m;
      moved.set_point(v, s * x);
      const int64_t pairs = count_self_intersections(moved);
      EXPECT_EQ(guard.adds_intersections(made, replaced), pairs > 0) << "cell " << cell << ", scale " << s;
      through += pairs > 0;
    }
    EXPECT_GT(through, 0);
    EXPECT_LT(through, 4);
  }
}

TEST(FoldChange, CountsTheFoldOfAVertexPushedIn) {
  TriMesh m = shapes::icosphere(2);
  ASSERT_EQ(count_folded(m), 0);
  const VertexHandle v(3);
  std::vector<TriangleRef> made;
  std::vector<FaceHandle> replaced;
  for (double s : {1.0, 0.95, 0.3, -0.5}) {
    fan_at(m, v, s * m.point(v), made, replaced);
    const FoldChange c = fold_change(m, replaced, made);
    TriMesh moved = m;
    moved.set_point(v, s * m.point(v));
    EXPECT_EQ(c.before, 0);
    EXPECT_EQ(c.after, count_folded(moved)) << "scale " << s;
  }
  fan_at(m, v, 0.3 * m.point(v), made, replaced);
  EXPECT_GT(fold_change(m, replaced, made).after, 0);
}

}  // namespace
}  // namespace remesh::quality

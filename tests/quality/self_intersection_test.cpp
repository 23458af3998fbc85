// The triangle pair test (core/quality/self_intersection.h: triangles_intersect): constructed
// cases and independent integer oracles.
#include "core/quality/self_intersection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <random>
#include <vector>

namespace remesh {
namespace {

using quality::TriangleRef;
using quality::triangles_intersect;

constexpr double kU = 0x1p-53;  // ulp of 0.5

TriangleRef tri(const Vec3& a, const Vec3& b, const Vec3& c, std::array<int, 3> ids = {-1, -1, -1}) {
  return TriangleRef{{a, b, c}, ids};
}

// Both argument orders and every rotation of the corners give the same answer.
bool intersect_checked(const TriangleRef& a, const TriangleRef& b) {
  const bool r = triangles_intersect(a, b);
  for (int s = 0; s < 3; ++s) {
    TriangleRef ra, rb;
    for (int i = 0; i < 3; ++i) {
      ra.points[i] = a.points[(i + s) % 3];
      ra.vertices[i] = a.vertices[(i + s) % 3];
      rb.points[i] = b.points[(i + 2 * s) % 3];
      rb.vertices[i] = b.vertices[(i + 2 * s) % 3];
    }
    EXPECT_EQ(triangles_intersect(ra, rb), r) << "rotation " << s;
    EXPECT_EQ(triangles_intersect(rb, ra), r) << "swapped, rotation " << s;
  }
  return r;
}

// ---- Pair test: constructed cases ----

const Vec3 kO(0, 0, 0), kX(1, 0, 0), kY(0, 1, 0);

TEST(TrianglePair, DisjointSeparatedTouchingAndCrossing) {
  const auto t = tri(kO, kX, kY);
  EXPECT_FALSE(intersect_checked(t, tri(Vec3(0, 0, 1), Vec3(1, 0, 1), Vec3(0, 1, 1))));
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.2, 0.2, -1), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1))));
  // Touching: a vertex on the face, a vertex on an edge, edge across edge.
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.2, 0.2, 0), Vec3(0.3, 0.2, 1), Vec3(0.2, 0.3, 1))));
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.5, 0.5, 0), Vec3(1, 1, 1), Vec3(1, 1, -1))));
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.5, -1, 0), Vec3(0.5, 1, 0.5), Vec3(0.5, 1, -0.5))));
  // Passing just beside the hypotenuse x + y = 1.
  EXPECT_FALSE(intersect_checked(t, tri(Vec3(0.5, 0.5 + 2 * kU, 0), Vec3(1, 1, 1), Vec3(1, 1, -1))));
  // A face through the plane whose crossing segment misses the triangle.
  EXPECT_FALSE(intersect_checked(t, tri(Vec3(2, 2, -1), Vec3(2, 3, 1), Vec3(3, 2, 1))));
}

TEST(TrianglePair, CoplanarOverlapTouchAndMiss) {
  const auto t = tri(kO, Vec3(2, 0, 0), Vec3(0, 2, 0));
  // Vertex on the hypotenuse x + y = 2: touching only.
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(1, 1, 0), Vec3(2, 2, 0), Vec3(3, 0.5, 0))));
  // One ulp outside it.
  EXPECT_FALSE(intersect_checked(t, tri(Vec3(1, 1 + 0x1p-52, 0), Vec3(2, 2, 0), Vec3(3, 0.5, 0))));
  // Star of David: edges cross, no vertex inside the other.
  EXPECT_TRUE(intersect_checked(tri(kO, Vec3(4, 0, 0), Vec3(2, 3, 0)),
                                tri(Vec3(0, 2, 0), Vec3(4, 2, 0), Vec3(2, -1, 0))));
  // One inside the other; disjoint; sharing part of an edge.
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.2, 0.2, 0), Vec3(0.5, 0.2, 0), Vec3(0.2, 0.5, 0))));
  EXPECT_FALSE(intersect_checked(t, tri(Vec3(3, 3, 0), Vec3(4, 3, 0), Vec3(3, 4, 0))));
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.5, 0, 0), Vec3(3, 0, 0), Vec3(1, -1, 0))));
  // Kettner's grid again, in the plane z = 0: T2's corner p = (0.5 + i u, 0.5 + j u) next to
  // T1's edge on the line y = x, T2's other corners on the far side y < x. They touch or
  // overlap exactly when j >= i; p - (12, 12) rounds in double precision.
  const auto near = tri(Vec3(12, 12, 0), Vec3(-24, -24, 0), Vec3(-30, 10, 0));
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const Vec3 p(0.5 + i * kU, 0.5 + j * kU, 0);
      EXPECT_EQ(intersect_checked(near, tri(p, Vec3(5, -20, 0), Vec3(10, -15, 0))), j >= i)
          << i << " " << j;
    }
  // A tilted common plane (x = y), where no projection is exact by construction.
  const auto tilted = tri(Vec3(-10, -10, -10), Vec3(20, 20, -10), Vec3(0, 0, 20));
  EXPECT_TRUE(intersect_checked(tilted, tri(Vec3(1, 1, 1), Vec3(2, 2, 1), Vec3(1, 1, 2))));
  EXPECT_FALSE(intersect_checked(tilted, tri(Vec3(30, 30, 1), Vec3(31, 31, 1), Vec3(30, 30, 2))));
}

// The tilted triangle in the plane x = y and a face reaching it from the side x > y: they
// meet exactly when the near corner d = (0.5 + i u, 0.5 + j u, 0.3) is on the plane or
// beyond it (i <= j). Also 1e8 away from the origin.
TEST(TrianglePair, NearCoplanarTouchIsExact) {
  for (const double shift : {0.0, 1e8}) {
    const double u = shift == 0 ? kU : 0x1p-26;
    const Vec3 o(shift, shift, 0);
    const auto t = tri(o + Vec3(-10, -10, -10), o + Vec3(20, 20, -10), o + Vec3(0, 0, 20));
    for (int i = -3; i <= 3; ++i)
      for (int j = -3; j <= 3; ++j) {
        const Vec3 d(shift + 0.5 + i * u, shift + 0.5 + j * u, 0.3);
        const auto s = tri(d, o + Vec3(10, -10, 1.3), o + Vec3(10, -10, -0.7));
        EXPECT_EQ(intersect_checked(t, s), i <= j) << shift << " " << i << " " << j;
      }
  }
}

TEST(TrianglePair, SharedVertex) {
  const auto t = tri(kO, kX, kY, {0, 1, 2});
  // Touching at the shared vertex only.
  EXPECT_FALSE(intersect_checked(t, tri(kO, Vec3(-1, 0, 1), Vec3(0, -1, 1), {0, 3, 4})));
  // The same points with no shared vertex: the touch counts.
  EXPECT_TRUE(intersect_checked(tri(kO, kX, kY), tri(kO, Vec3(-1, 0, 1), Vec3(0, -1, 1))));
  // Piercing from the shared vertex into the face; crossing the opposite edge.
  EXPECT_TRUE(intersect_checked(t, tri(kO, Vec3(0.5, 0.2, 1), Vec3(0.2, 0.5, -1), {0, 3, 4})));
  EXPECT_TRUE(intersect_checked(t, tri(kO, Vec3(2, 2, 1), Vec3(2, 2, -1), {0, 3, 4})));
  // The other face's opposite edge pierces this one away from the vertex.
  EXPECT_TRUE(intersect_checked(t, tri(kO, Vec3(0.3, 0.3, 1), Vec3(0.3, 0.3, -1), {0, 3, 4})));
  // Coplanar: sectors apart, sectors overlapping, one common edge ray, back to back.
  EXPECT_FALSE(intersect_checked(t, tri(kO, Vec3(-1, 0, 0), Vec3(0, -1, 0), {0, 3, 4})));
  EXPECT_TRUE(intersect_checked(t, tri(kO, Vec3(1, 1, 0), Vec3(2, 0.5, 0), {0, 3, 4})));
  EXPECT_TRUE(intersect_checked(t, tri(kO, Vec3(0, -1, 0), Vec3(2, 0, 0), {0, 3, 4})));
  EXPECT_FALSE(intersect_checked(t, tri(kO, Vec3(0, -1, 0), Vec3(-2, 0, 0), {0, 3, 4})));
  // Non-coplanar, a common edge ray (folded along the x axis, the other face longer).
  EXPECT_TRUE(intersect_checked(t, tri(kO, Vec3(2, 0, 0), Vec3(1, 0, 1), {0, 3, 4})));
  // Non-coplanar, meeting the line through the vertex only there.
  EXPECT_FALSE(intersect_checked(t, tri(kO, Vec3(-1, 0, 0), Vec3(-1, 0, 1), {0, 3, 4})));
  // Near-coplanar: the far corner 1 ulp above or below the plane z = 0 with the other corner
  // below it; the face then dips into the triangle (ulp < 0) or only touches at the vertex.
  EXPECT_TRUE(intersect_checked(t, tri(kO, Vec3(0.25, 0.25, -0x1p-60), Vec3(-1, -1, 1), {0, 3, 4})));
  EXPECT_FALSE(intersect_checked(t, tri(kO, Vec3(0.25, 0.25, 0x1p-60), Vec3(-1, -1, 1), {0, 3, 4})));
}

TEST(TrianglePair, SharedEdge) {
  const auto t = tri(kO, kX, kY, {0, 1, 2});
  EXPECT_FALSE(intersect_checked(t, tri(kO, kX, Vec3(0.3, -1, 0), {0, 1, 3})));   // flat
  EXPECT_TRUE(intersect_checked(t, tri(kO, kX, Vec3(0.3, 0.5, 0), {0, 1, 3})));   // folded
  EXPECT_TRUE(intersect_checked(t, tri(kO, kX, Vec3(5, 5, 0), {0, 1, 3})));       // folded, larger
  EXPECT_FALSE(intersect_checked(t, tri(kO, kX, Vec3(0.3, 0.5, 1e-70), {0, 1, 3})));
  EXPECT_FALSE(intersect_checked(t, tri(kO, kX, Vec3(0.3, -1, 1), {0, 1, 3})));
  // Edge order reversed in the other face (as in a consistently oriented mesh).
  EXPECT_TRUE(intersect_checked(t, tri(kX, kO, Vec3(0.3, 0.5, 0), {1, 0, 3})));
  // In the tilted plane x = y, folded exactly when the far corner is on it (i == j).
  const auto s = tri(kO, Vec3(1, 1, 0), Vec3(0, 0, 1), {0, 1, 2});
  for (int i = -3; i <= 3; ++i)
    for (int j = -3; j <= 3; ++j) {
      const Vec3 d(0.5 + i * kU, 0.5 + j * kU, 0.3);
      EXPECT_EQ(intersect_checked(s, tri(kO, Vec3(1, 1, 0), d, {0, 1, 3})), i == j) << i << " " << j;
    }
  // The same three vertices: coinciding faces.
  EXPECT_TRUE(intersect_checked(t, tri(kO, kY, kX, {0, 2, 1})));
}

TEST(TrianglePair, DegenerateFacesAreSegmentsOrPoints) {
  const auto t = tri(kO, kX, kY);
  // A segment (collinear corners) through the face, beside it, lying in it.
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0.5))));
  EXPECT_FALSE(intersect_checked(t, tri(Vec3(2, 2, -1), Vec3(2, 2, 1), Vec3(2, 2, 0.5))));
  EXPECT_TRUE(intersect_checked(t, tri(Vec3(0.1, 0.1, 0), Vec3(0.3, 0.1, 0), Vec3(0.2, 0.1, 0))));
  EXPECT_FALSE(intersect_checked(t, tri(Vec3(-0.1, 2, 0), Vec3(-0.1, -2, 0), Vec3(-0.1, 0, 0))));
  // A point (three coincident corners) on the face and off it.
  const Vec3 p(0.25, 0.25, 0), q(0.25, 0.25, 1e-9);
  EXPECT_TRUE(intersect_checked(t, tri(p, p, p)));
  EXPECT_FALSE(intersect_checked(t, tri(q, q, q)));
  // Two segments: crossing, collinear overlapping, collinear apart, skew.
  const auto seg = tri(Vec3(0, 0, 5), Vec3(2, 0, 5), Vec3(1, 0, 5));
  EXPECT_TRUE(intersect_checked(seg, tri(Vec3(1, -1, 5), Vec3(1, 1, 5), Vec3(1, 0.5, 5))));
  EXPECT_TRUE(intersect_checked(seg, tri(Vec3(1.5, 0, 5), Vec3(3, 0, 5), Vec3(2.5, 0, 5))));
  EXPECT_FALSE(intersect_checked(seg, tri(Vec3(2.5, 0, 5), Vec3(3, 0, 5), Vec3(2.75, 0, 5))));
  EXPECT_FALSE(intersect_checked(seg, tri(Vec3(1, -1, 6), Vec3(1, 1, 4.5), Vec3(1, 1, 4.5))));
  // A degenerate face sharing a vertex v: a segment through v along a proper face's edge
  // overlaps it beyond v; one ending at v does not.
  const auto f = tri(kO, kX, kY, {0, 1, 2});
  EXPECT_TRUE(intersect_checked(f, tri(kO, Vec3(-1, 0, 0), Vec3(0.5, 0, 0), {0, 3, 4})));
  EXPECT_FALSE(intersect_checked(f, tri(kO, Vec3(-1, 0, 0), Vec3(-0.5, 0, 0), {0, 3, 4})));
  EXPECT_TRUE(intersect_checked(f, tri(kO, Vec3(0.25, 0.25, 0), Vec3(0.5, 0.5, 0), {0, 3, 4})));
  // A degenerate face on a shared edge's line never meets a proper face beyond the edge;
  // two such faces do when both extend past the same end.
  EXPECT_FALSE(intersect_checked(f, tri(kO, kX, Vec3(3, 0, 0), {0, 1, 3})));
  const auto g = tri(kO, kX, Vec3(2, 0, 0), {0, 1, 2});
  EXPECT_TRUE(intersect_checked(g, tri(kO, kX, Vec3(3, 0, 0), {0, 1, 3})));
  EXPECT_FALSE(intersect_checked(g, tri(kO, kX, Vec3(-3, 0, 0), {0, 1, 3})));
  EXPECT_FALSE(intersect_checked(g, tri(kO, kX, Vec3(0.5, 0, 0), {0, 1, 3})));
  // A shared edge whose two vertices sit at one position: the shared-vertex rule there.
  const auto h = tri(kO, kO, kX, {0, 1, 2});
  EXPECT_TRUE(intersect_checked(h, tri(kO, kO, Vec3(2, 0, 0), {0, 1, 3})));
  EXPECT_FALSE(intersect_checked(h, tri(kO, kO, Vec3(-1, 0, 0), {0, 1, 3})));
  EXPECT_FALSE(intersect_checked(h, tri(kO, kO, kY, {0, 1, 3})));
}

// ---- Pair test against an independent oracle ----

using I3 = std::array<int64_t, 3>;

I3 sub(const I3& a, const I3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
I3 cross(const I3& a, const I3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
int64_t dot(const I3& a, const I3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
int64_t det(const I3& a, const I3& b, const I3& c) { return dot(cross(a, b), c); }
int64_t orient(const I3& a, const I3& b, const I3& c, const I3& d) {
  return det(sub(b, a), sub(c, a), sub(d, a));
}
int sgn(int64_t v) { return (v > 0) - (v < 0); }

// Whether the origin lies in the convex hull of small integer points: by Caratheodory, in the
// hull of some affinely independent subset of at most four of them.
bool origin_in_hull(const std::vector<I3>& p) {
  const I3 o{0, 0, 0};
  const size_t n = p.size();
  for (size_t i = 0; i < n; ++i) {
    if (p[i] == o) return true;
    for (size_t j = i + 1; j < n; ++j) {
      if (cross(p[i], p[j]) == o && dot(p[i], p[j]) < 0) return true;
      for (size_t k = j + 1; k < n; ++k) {
        const I3 nrm = cross(sub(p[j], p[i]), sub(p[k], p[i]));
        if (nrm != o && det(p[i], p[j], p[k]) == 0 &&
            dot(cross(sub(p[j], p[i]), sub(o, p[i])), nrm) >= 0 &&
            dot(cross(sub(p[k], p[j]), sub(o, p[j])), nrm) >= 0 &&
            dot(cross(sub(p[i], p[k]), sub(o, p[k])), nrm) >= 0)
          return true;
        for (size_t l = k + 1; l < n; ++l) {
          const int s = sgn(orient(p[i], p[j], p[k], p[l]));
          if (s != 0 && sgn(orient(o, p[j], p[k], p[l])) != -s &&
              sgn(orient(p[i], o, p[k], p[l])) != -s && sgn(orient(p[i], p[j], o, p[l])) != -s &&
              sgn(orient(p[i], p[j], p[k], o)) != -s)
            return true;
        }
      }
    }
  }
  return false;
}

// The directions at v of the cone of (v, a0, a1) and, negated, of (v, b0, b1), zero ones left
// out: the origin lies in their hull exactly when the two cones share a direction.
std::vector<I3> opposed_cone_directions(const I3& v, const std::array<I3, 2>& a, const std::array<I3, 2>& b) {
  std::vector<I3> dirs;
  for (const I3& x : a)
    if (x != v) dirs.push_back(sub(x, v));
  for (const I3& x : b)
    if (x != v) dirs.push_back(sub(v, x));
  return dirs;
}

// Whether the directions from v to s[0] and s[1] are parallel (or one is zero).
bool parallel_at(const I3& v, const std::array<I3, 2>& s) {
  return cross(sub(s[0], v), sub(s[1], v)) == I3{0, 0, 0};
}

Vec3 to_vec(const I3& a) {
  return Vec3(static_cast<double>(a[0]), static_cast<double>(a[1]), static_cast<double>(a[2]));
}

// Random triangles with corners on the grid {-2..2}^3 (many degenerate, coplanar and touching
// pairs). No shared vertex: the triangles meet exactly when the origin lies in the hull of the
// differences of their corners. One shared vertex v: they meet beyond v exactly when the
// cones at v share a direction, i.e. the origin lies in the hull of the directions of one and
// the negated directions of the other (cones without a line through v only).
TEST(TrianglePair, MatchesMinkowskiOracleOnIntegerGrid) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> c(-2, 2);
  auto point = [&] { return I3{c(rng), c(rng), c(rng)}; };
  int met[2] = {0, 0}, beyond[2] = {0, 0};
  for (int n = 0; n < 4000; ++n) {
    const std::array<I3, 3> a{point(), point(), point()}, b{point(), point(), point()};
    std::vector<I3> diff;
    for (const auto& x : a)
      for (const auto& y : b) diff.push_back(sub(x, y));
    const bool expected = origin_in_hull(diff);
    ++met[expected];
    ASSERT_EQ(intersect_checked(tri(to_vec(a[0]), to_vec(a[1]), to_vec(a[2])),
                                tri(to_vec(b[0]), to_vec(b[1]), to_vec(b[2]))),
              expected)
        << n;
  }
  for (int n = 0; n < 4000; ++n) {
    const I3 v = point();
    const std::array<I3, 2> a{point(), point()}, b{point(), point()};
    const auto line = [&](const std::array<I3, 2>& s) {
      return parallel_at(v, s) && dot(sub(s[0], v), sub(s[1], v)) < 0;
    };
    if (line(a) || line(b)) continue;
    const std::vector<I3> dirs = opposed_cone_directions(v, a, b);
    const bool has_a = std::any_of(a.begin(), a.end(), [&](const I3& x) { return x != v; });
    const bool has_b = std::any_of(b.begin(), b.end(), [&](const I3& x) { return x != v; });
    const bool expected = has_a && has_b && origin_in_hull(dirs);
    ++beyond[expected];
    ASSERT_EQ(intersect_checked(tri(to_vec(v), to_vec(a[0]), to_vec(a[1]), {0, 1, 2}),
                                tri(to_vec(v), to_vec(b[0]), to_vec(b[1]), {0, 3, 4})),
              expected)
        << n;
  }
  EXPECT_GT(std::min(met[0], met[1]), 500);
  EXPECT_GT(std::min(beyond[0], beyond[1]), 500);
}

// Flat and nearly flat fans, as around a lat-long pole or on a CAD part's flat side: faces
// around a shared vertex (and across a shared edge) at most a unit in a few thousand out of
// one plane, often exactly in it, where the faces' own planes are left to exact arithmetic and
// separating planes through the shared vertex or edge settle most pairs first. Against the
// integer oracles (coordinates small enough for their 64-bit products): the cones at v share
// a direction (vertex), or the faces are coplanar with their far vertices on one side of the
// edge (edge).
TEST(TrianglePair, NearlyFlatFansMatchIntegerOracles) {
  std::mt19937 rng(17);
  std::uniform_int_distribution<int> wide(-3000, 3000), low(-1, 1);
  auto point = [&] { return I3{wide(rng), wide(rng), low(rng)}; };
  int beyond[2] = {0, 0};
  for (int n = 0; n < 6000; ++n) {
    const I3 v = n % 2 ? I3{0, 0, 0} : point();
    const std::array<I3, 2> a{point(), point()}, b{point(), point()};
    if (parallel_at(v, a) || parallel_at(v, b)) continue;
    const bool expected = origin_in_hull(opposed_cone_directions(v, a, b));
    ++beyond[expected];
    ASSERT_EQ(intersect_checked(tri(to_vec(v), to_vec(a[0]), to_vec(a[1]), {0, 1, 2}),
                                tri(to_vec(v), to_vec(b[0]), to_vec(b[1]), {0, 3, 4})),
              expected)
        << n;
  }
  EXPECT_GT(std::min(beyond[0], beyond[1]), 1000);
  int folded[2] = {0, 0};
  for (int n = 0; n < 6000; ++n) {
    I3 u = point(), w = point(), x = point(), y = point();
    if (n % 3 == 0) x[2] = y[2] = u[2] = w[2] = 1;  // exactly coplanar, an axis plane
    if (n % 3 == 1) {  // exactly coplanar, a tilted plane: i e1 + j e2 for integers i, j
      std::uniform_int_distribution<int> small(-20, 20), step(-100, 100);
      const I3 e1{small(rng), small(rng), small(rng)}, e2{small(rng), small(rng), small(rng)};
      for (I3* p : {&u, &w, &x, &y}) {
        const int64_t i = step(rng), j = step(rng);
        *p = {i * e1[0] + j * e2[0], i * e1[1] + j * e2[1], i * e1[2] + j * e2[2]};
      }
    }
    const I3 e = sub(w, u), nx = cross(e, sub(x, u)), ny = cross(e, sub(y, u));
    if (nx == I3{0, 0, 0} || ny == I3{0, 0, 0}) continue;
    const bool expected = orient(u, w, x, y) == 0 && dot(nx, ny) > 0;
    ++folded[expected];
    ASSERT_EQ(intersect_checked(tri(to_vec(u), to_vec(w), to_vec(x), {0, 1, 2}),
                                tri(to_vec(w), to_vec(u), to_vec(y), {1, 0, 3})),
              expected)
        << n;
  }
  EXPECT_GT(std::min(folded[0], folded[1]), 1000);
}

}  // namespace
}  // namespace remesh

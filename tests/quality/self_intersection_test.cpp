#include "core/quality/self_intersection.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core/io/mesh_io.h"
#include "core/quality/predicates.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh {
namespace {

using predicates::orient2d;
using predicates::orient3d;
using quality::TriangleRef;
using quality::triangles_intersect;

__extension__ typedef __int128 Int128;

constexpr double kU = 0x1p-53;  // ulp of 0.5

int sign_of(Int128 v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

// ((b - a) x (c - a)) . (d - a) in integer arithmetic (coordinates integers below 2^30).
int orient3d_int(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  Int128 u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = static_cast<Int128>(b[k]) - static_cast<Int128>(a[k]);
    v[k] = static_cast<Int128>(c[k]) - static_cast<Int128>(a[k]);
    w[k] = static_cast<Int128>(d[k]) - static_cast<Int128>(a[k]);
  }
  const Int128 n0 = u[1] * v[2] - u[2] * v[1], n1 = u[2] * v[0] - u[0] * v[2],
               n2 = u[0] * v[1] - u[1] * v[0];
  return sign_of(n0 * w[0] + n1 * w[1] + n2 * w[2]);
}

// The same determinant in plain double arithmetic.
int orient3d_naive(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double det = ((b - a).cross(c - a)).dot(d - a);
  return det > 0 ? 1 : (det < 0 ? -1 : 0);
}

int orient2d_naive(double ax, double ay, double bx, double by, double cx, double cy) {
  const double det = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax);
  return det > 0 ? 1 : (det < 0 ? -1 : 0);
}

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

// ---- Predicates ----

TEST(Predicates, BasicSigns) {
  EXPECT_EQ(orient2d(0, 0, 1, 0, 0, 1), 1);
  EXPECT_EQ(orient2d(0, 0, 0, 1, 1, 0), -1);
  EXPECT_EQ(orient2d(0, 0, 1, 1, 3, 3), 0);
  EXPECT_EQ(orient2d(1, 1, 1, 1, 1, 1), 0);
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(orient3d(a, b, c, Vec3(0.2, 0.3, 1)), 1);
  EXPECT_EQ(orient3d(a, b, c, Vec3(0.2, 0.3, -1)), -1);
  EXPECT_EQ(orient3d(a, b, c, Vec3(5, -7, 0)), 0);
  EXPECT_EQ(orient3d(a, b, Vec3(2, 0, 0), Vec3(0, 0, 1)), 0);  // collinear a, b, c
  // orient2d_projected(axis) is the sign of component axis of (b - a) x (c - a).
  const Vec3 p(0.1, 0.7, -0.4), q(1.3, -0.2, 0.5), r(-0.6, 0.9, 1.1);
  const Vec3 n = (q - p).cross(r - p);
  for (int axis = 0; axis < 3; ++axis)
    EXPECT_EQ(predicates::orient2d_projected(p, q, r, axis), n[axis] > 0 ? 1 : -1);
}

// The classroom example of Kettner et al. (2008): points 0.5 + i ulp near the line y = x,
// against (12, 12) and (24, 24); the exact sign is sign(j - i).
TEST(Predicates, Orient2dNearCollinearGridIsExact) {
  int naive_wrong = 0;
  for (int i = 0; i < 64; ++i)
    for (int j = 0; j < 64; ++j) {
      const double px = 0.5 + i * kU, py = 0.5 + j * kU;
      const int expected = (j > i) - (j < i);
      EXPECT_EQ(orient2d(px, py, 12, 12, 24, 24), expected) << i << " " << j;
      EXPECT_EQ(orient2d(12, 12, 24, 24, px, py), expected) << i << " " << j;
      naive_wrong += orient2d_naive(px, py, 12, 12, 24, 24) != expected;
    }
  EXPECT_GT(naive_wrong, 0) << "the grid no longer defeats plain double evaluation";
}

// The plane x = y through a, b, c; d = (0.5 + i u, 0.5 + j u, 0.3) lies on the normal's side
// exactly when i > j. Also with d near (1e8, 1e8) (ulp 2^-26 there) and a plane spanning
// 2e8, where d - a rounds.
TEST(Predicates, Orient3dNearCoplanarIsExact) {
  for (const double shift : {0.0, 1e8}) {
    const double u = shift == 0 ? kU : 0x1p-26;
    const Vec3 a = shift == 0 ? Vec3(12, 12, -1) : Vec3(-shift, -shift, -1);
    const Vec3 b = shift == 0 ? Vec3(24, 24, 0) : Vec3(shift + 24, shift + 24, 0);
    const Vec3 c = shift == 0 ? Vec3(0, 0, 2) : Vec3(3, 3, 2);
    int naive_wrong = 0;
    for (int i = -20; i <= 20; ++i)
      for (int j = -20; j <= 20; ++j) {
        const Vec3 d(shift + 0.5 + i * u, shift + 0.5 + j * u, 0.3);
        const int expected = (i > j) - (i < j);
        EXPECT_EQ(orient3d(a, b, c, d), expected) << shift << " " << i << " " << j;
        EXPECT_EQ(orient3d(d, a, b, c), -expected) << shift << " " << i << " " << j;
        naive_wrong += orient3d_naive(a, b, c, d) != expected;
      }
    EXPECT_GT(naive_wrong, 0) << "shift " << shift << ": plain double evaluation is right everywhere";
  }
}

// Large integer coordinates (exact doubles): nearly coplanar quadruples, checked against
// 128-bit integer arithmetic. Products reach 2^93, far beyond double precision.
TEST(Predicates, Orient3dMatchesIntegerArithmetic) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int64_t> coord(-(int64_t{1} << 30), int64_t{1} << 30);
  std::uniform_real_distribution<double> t(-1.5, 1.5);
  std::uniform_int_distribution<int> offset(-1, 1);
  int zeros = 0, naive_wrong = 0;
  for (int n = 0; n < 20000; ++n) {
    Vec3 a, b, c, d;
    for (int k = 0; k < 3; ++k) {
      a[k] = static_cast<double>(coord(rng) / 2);
      b[k] = static_cast<double>(coord(rng) / 2);
      c[k] = static_cast<double>(coord(rng) / 2);
    }
    const double s = t(rng), r = t(rng);
    for (int k = 0; k < 3; ++k)
      d[k] = std::round(a[k] + s * (b[k] - a[k]) + r * (c[k] - a[k])) + offset(rng);
    if (n % 4 == 0) d = Vec3(std::round((a[0] + b[0]) / 2), std::round((a[1] + b[1]) / 2), std::round((a[2] + b[2]) / 2));
    if (n % 8 == 0) c = 2 * b - a;  // collinear a, b, c
    const int expected = orient3d_int(a, b, c, d);
    ASSERT_EQ(orient3d(a, b, c, d), expected) << n;
    ASSERT_EQ(orient3d(b, c, a, d), expected) << n;
    ASSERT_EQ(orient3d(b, a, c, d), -expected) << n;
    zeros += expected == 0;
    naive_wrong += orient3d_naive(a, b, c, d) != expected;
  }
  EXPECT_GT(zeros, 1000);
  EXPECT_GT(naive_wrong, 100);
}

// Points in an axis-aligned plane (one coordinate shared by all four) are coplanar, which
// orient3d settles without its expansions; one point an ulp or an integer off that plane is
// not, whatever the other coordinates (nearly collinear, 2^30 apart): against 128-bit integers.
TEST(Predicates, Orient3dInAxisAlignedPlanesMatchesIntegerArithmetic) {
  std::mt19937_64 rng(5);
  std::uniform_int_distribution<int64_t> coord(-(int64_t{1} << 30), int64_t{1} << 30);
  std::uniform_int_distribution<int> pick(0, 2), off(-2, 2);
  int zeros = 0, off_plane = 0;
  for (int n = 0; n < 20000; ++n) {
    std::array<Vec3, 4> p;
    for (auto& x : p)
      for (int k = 0; k < 3; ++k) x[k] = static_cast<double>(coord(rng) / 4);
    if (n % 3 == 0) p[2] = Vec3(std::round((p[0][0] + p[1][0]) / 2), std::round((p[0][1] + p[1][1]) / 2),
                                std::round((p[0][2] + p[1][2]) / 2));  // nearly collinear
    const int k = pick(rng);
    for (auto& x : p) x[k] = p[0][k];
    const int moved = n % 5;  // 4: none
    if (moved < 4) p[static_cast<size_t>(moved)][k] += off(rng);
    const int expected = orient3d_int(p[0], p[1], p[2], p[3]);
    ASSERT_EQ(orient3d(p[0], p[1], p[2], p[3]), expected) << n;
    ASSERT_EQ(orient3d(p[3], p[1], p[0], p[2]), expected) << n;
    zeros += expected == 0;
    off_plane += expected != 0;
  }
  EXPECT_GT(zeros, 5000);
  EXPECT_GT(off_plane, 5000);
  // a, b, c in the plane z = 0 and collinear to 2^-52 (their cross product is 1, against
  // terms of 2^52): the double evaluation cannot settle d = (5, 3, +-1), which is off it.
  const Vec3 p0(0, 0, 0), p1(0x1p26, 0x1p26 + 1, 0), p2(0x1p26 - 1, 0x1p26, 0);
  EXPECT_EQ(orient3d(p0, p1, p2, Vec3(5, 3, 1)), 1);
  EXPECT_EQ(orient3d(p0, p1, p2, Vec3(5, 3, -1)), -1);
  EXPECT_EQ(orient3d(p0, p1, p2, Vec3(5, 3, 0)), 0);
  EXPECT_EQ(predicates::orient3d_filtered(p0, p1, p2, Vec3(5, 3, 1)), predicates::kUnsettled);
  // An ulp off the plane z = 0.1 at a far point: not coplanar.
  const Vec3 a(0, 0, 0.1), b(1e6, 1, 0.1), c(1, 1e6, 0.1);
  EXPECT_EQ(orient3d(a, b, c, Vec3(3, 7, 0.1)), 0);
  EXPECT_EQ(orient3d(a, b, c, Vec3(3, 7, std::nextafter(0.1, 1.0))), orient3d(a, b, c, Vec3(3, 7, 1)));
  EXPECT_EQ(orient3d(a, b, c, Vec3(3, 7, std::nextafter(0.1, 0.0))), orient3d(a, b, c, Vec3(3, 7, -1)));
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
    std::vector<I3> dirs;
    bool line = false;
    for (const auto* side : {&a, &b}) {
      const I3 g0 = sub((*side)[0], v), g1 = sub((*side)[1], v);
      line |= cross(g0, g1) == I3{0, 0, 0} && dot(g0, g1) < 0;
      for (const I3& g : {g0, g1})
        if (g != I3{0, 0, 0}) dirs.push_back(side == &a ? g : sub(I3{0, 0, 0}, g));
    }
    if (line) continue;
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
    std::vector<I3> dirs;
    bool degenerate = false;
    for (const auto* side : {&a, &b}) {
      const I3 g0 = sub((*side)[0], v), g1 = sub((*side)[1], v);
      degenerate |= cross(g0, g1) == I3{0, 0, 0};
      dirs.push_back(side == &a ? g0 : sub(I3{0, 0, 0}, g0));
      dirs.push_back(side == &a ? g1 : sub(I3{0, 0, 0}, g1));
    }
    if (degenerate) continue;
    const bool expected = origin_in_hull(dirs);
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

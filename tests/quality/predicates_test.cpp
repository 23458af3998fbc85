// The exact orientation predicates (core/quality/predicates.h) against integer arithmetic and
// near-degenerate grids.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/mesh/tri_mesh.h"
#include "core/quality/predicates.h"

namespace remesh {
namespace {

using predicates::orient2d;
using predicates::orient3d;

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

}  // namespace
}  // namespace remesh

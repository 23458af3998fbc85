// core/geometry/angles.h: angles of triangles whose angles are known (right isosceles,
// equilateral, 30-60-90, a needle and a degenerate one), invariance under the order of the
// corners, and the atan2 form's accuracy near 0 and pi where acos loses digits.
#include "core/geometry/angles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace remesh::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Angles, BetweenVectors) {
  EXPECT_DOUBLE_EQ(angle_between(Vec3(1, 0, 0), Vec3(0, 2, 0)), kPi / 2);
  EXPECT_DOUBLE_EQ(angle_between(Vec3(1, 0, 0), Vec3(-3, 0, 0)), kPi);
  EXPECT_DOUBLE_EQ(angle_between(Vec3(1, 1, 0), Vec3(1, 0, 0)), kPi / 4);
  EXPECT_EQ(angle_between(Vec3(0, 0, 1), Vec3(0, 0, 5)), 0.0);
  EXPECT_EQ(angle_between(Vec3::Zero(), Vec3(1, 2, 3)), 0.0);  // zero vector: 0, not NaN
  // 1e-9 rad: acos(cos(1e-9)) is 0 in doubles; atan2 keeps the angle to rounding.
  const double t = 1e-9;
  EXPECT_NEAR(angle_between(Vec3(1, 0, 0), Vec3(std::cos(t), std::sin(t), 0)), t, 1e-22);
  EXPECT_NEAR(angle_between(Vec3(1, 0, 0), Vec3(-std::cos(t), std::sin(t), 0)), kPi - t, 1e-15);
}

TEST(Angles, KnownTriangles) {
  const auto right = triangle_angles(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0));
  EXPECT_DOUBLE_EQ(right[0], kPi / 2);
  EXPECT_DOUBLE_EQ(right[1], kPi / 4);
  EXPECT_DOUBLE_EQ(right[2], kPi / 4);

  const auto equi = triangle_angles(Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(1, std::sqrt(3.0), 0));
  for (double a : equi) EXPECT_NEAR(a, kPi / 3, 1e-15);

  // 30-60-90 in a tilted plane, scaled: angles do not depend on position, size or plane.
  const Vec3 o(3, -1, 2), u = Vec3(1, 1, 0).normalized(), v = Vec3(0, 0, 1);
  const auto t = triangle_angles(o, o + 5 * std::sqrt(3.0) * u, o + 5 * v);
  EXPECT_NEAR(t[0], kPi / 2, 1e-15);
  EXPECT_NEAR(t[1], kPi / 6, 1e-15);
  EXPECT_NEAR(t[2], kPi / 3, 1e-15);
  EXPECT_NEAR(t[0] + t[1] + t[2], kPi, 1e-15);
}

TEST(Angles, CornerOrderAndDegenerateCorners) {
  const Vec3 a(0.1, 0.2, 0.3), b(1.7, -0.4, 0.2), c(0.5, 1.1, -0.6);
  EXPECT_EQ(corner_angle(a, b, c), corner_angle(a, c, b));  // the two sides swap: same bits
  const auto abc = triangle_angles(a, b, c), bca = triangle_angles(b, c, a);
  EXPECT_EQ(abc[1], bca[0]);
  EXPECT_EQ(abc[2], bca[1]);
  EXPECT_EQ(abc[0], bca[2]);
  EXPECT_NEAR(abc[0] + abc[1] + abc[2], kPi, 1e-14);

  // Needle: the short side 1e-8 long gives an angle of 1e-8 opposite it.
  const auto needle = triangle_angles(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(1, 1e-8, 0));
  EXPECT_NEAR(needle[0], 1e-8, 1e-22);
  EXPECT_DOUBLE_EQ(needle[1], kPi / 2);

  // Collinear corners: 0 at the ends, pi in the middle; a repeated point gives 0.
  const auto flat = triangle_angles(Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0));
  EXPECT_EQ(flat[0], 0.0);
  EXPECT_DOUBLE_EQ(flat[1], kPi);
  EXPECT_EQ(flat[2], 0.0);
  EXPECT_EQ(corner_angle(Vec3(1, 1, 1), Vec3(1, 1, 1), Vec3(2, 0, 0)), 0.0);
}

}  // namespace
}  // namespace remesh::geometry

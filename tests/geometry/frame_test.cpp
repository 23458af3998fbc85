// core/geometry/frame.h: the §1.2 frame is orthonormal and right-handed for normals in every
// direction (axes, diagonals, near-axis and random ones), keeps w as given, and picks its
// helper axis by the rule (|w.x| strictly largest: (0, 1, 0), otherwise (1, 0, 0)).
#include "core/geometry/frame.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace remesh::geometry {
namespace {

void expect_orthonormal(const Frame& f, const Vec3& w) {
  EXPECT_EQ(f.w, w);
  EXPECT_NEAR(f.t1.norm(), 1, 1e-15);
  EXPECT_NEAR(f.t2.norm(), 1, 1e-15);
  EXPECT_NEAR(f.t1.dot(f.t2), 0, 1e-15);
  EXPECT_NEAR(f.t1.dot(f.w), 0, 1e-15);
  EXPECT_NEAR(f.t2.dot(f.w), 0, 1e-15);
  EXPECT_NEAR((f.t1.cross(f.t2) - f.w).norm(), 0, 1e-15);  // right-handed
}

TEST(Frame, OrthonormalForAxesDiagonalsAndRandomNormals) {
  std::vector<Vec3> normals = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0),  Vec3(0, -1, 0),
                               Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(1, 1, 1),  Vec3(1, 1, 0),
                               Vec3(1, 0, 1), Vec3(-1, 1, 0), Vec3(1, 1e-12, 0)};
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int i = 0; i < 200; ++i) normals.emplace_back(g(rng), g(rng), g(rng));
  for (Vec3 w : normals) {
    w.normalize();
    SCOPED_TRACE(testing::Message() << "w = " << w.transpose());
    expect_orthonormal(tangent_frame(w), w);
  }
}

TEST(Frame, HelperAxisByTheRule) {
  // |w.x| largest: t1 comes from (0, 1, 0); for w = x it is y itself.
  Frame f = tangent_frame(Vec3(1, 0, 0));
  EXPECT_EQ(f.t1, Vec3(0, 1, 0));
  EXPECT_EQ(f.t2, Vec3(0, 0, 1));
  f = tangent_frame(Vec3(0, 0, 1));  // otherwise (1, 0, 0)
  EXPECT_EQ(f.t1, Vec3(1, 0, 0));
  EXPECT_EQ(f.t2, Vec3(0, 1, 0));
  // A tie between |w.x| and |w.y| is not "strictly largest": (1, 0, 0), orthogonalized.
  const Vec3 w = Vec3(1, 1, 0).normalized();
  f = tangent_frame(w);
  EXPECT_NEAR((f.t1 - Vec3(1, -1, 0).normalized()).norm(), 0, 1e-15);
  EXPECT_NEAR(f.t1.z(), 0, 1e-15);
}

}  // namespace
}  // namespace remesh::geometry

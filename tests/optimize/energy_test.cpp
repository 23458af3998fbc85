// docs/ALGORITHMS.md §12 item 4: isometry energy, gradient and Hessian (finite differences),
// invariance to rotation and scaling.
#include "core/optimize/isometry_energy.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/quality/quality.h"

namespace remesh::optimize {
namespace {

TEST(IsometryEnergy, TwoForEquilateralLargerOtherwise) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(3.0) / 2, 0);
  const auto e = vertex_energy(a, b, c);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.energy, 2.0, 1e-14);
  EXPECT_LT(e.gradient.norm(), 1e-13);  // equilateral is the minimum
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int k = 0; k < 100; ++k) {
    const Vec3 p(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng)), r(u(rng), u(rng), u(rng));
    EXPECT_GT(vertex_energy(p, q, r).energy, 2.0);
    EXPECT_NEAR(vertex_energy(p, q, r).energy, quality::triangle_energy(p, q, r), 1e-12);
  }
  EXPECT_FALSE(vertex_energy(a, b, Vec3(2, 0, 0)).valid);
}

TEST(IsometryEnergy, GradientAndHessianMatchFiniteDifferences) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  double worst_g = 0, worst_h = 0;
  for (int k = 0; k < 50; ++k) {
    const Vec3 x1(u(rng), u(rng), u(rng)), x2(u(rng), u(rng), u(rng)), x3(u(rng), u(rng), u(rng));
    const auto e = vertex_energy(x1, x2, x3);
    const double h = 1e-5;
    Vec3 g_fd;
    Mat3 h_fd;
    for (int i = 0; i < 3; ++i) {
      Vec3 dp = x1, dm = x1;
      dp[i] += h, dm[i] -= h;
      g_fd[i] = (vertex_energy(dp, x2, x3).energy - vertex_energy(dm, x2, x3).energy) / (2 * h);
      h_fd.col(i) = (vertex_energy(dp, x2, x3).gradient - vertex_energy(dm, x2, x3).gradient) /
                    (2 * h);
    }
    worst_g = std::max(worst_g, (g_fd - e.gradient).norm() / std::max(1.0, e.gradient.norm()));
    worst_h = std::max(worst_h, (h_fd - e.hessian).norm() / std::max(1.0, e.hessian.norm()));
    EXPECT_LT((e.hessian - e.hessian.transpose()).norm(), 1e-12 * e.hessian.norm());
  }
  std::printf("energy derivatives: worst relative FD error gradient %.2e, Hessian %.2e\n",
              worst_g, worst_h);
  EXPECT_LT(worst_g, 1e-6);
  EXPECT_LT(worst_h, 1e-6);
}

TEST(IsometryEnergy, InvariantUnderRotationAndScaling) {
  const Vec3 x1(0.1, 0.2, 0.3), x2(1.2, -0.1, 0.4), x3(0.3, 0.9, -0.2);
  const Mat3 r = Eigen::AngleAxisd(1.1, Vec3(1, -2, 0.5).normalized()).toRotationMatrix();
  const double s = 3.7;
  const Vec3 t(5, -2, 1);
  const auto e0 = vertex_energy(x1, x2, x3);
  const auto e1 = vertex_energy(s * r * x1 + t, s * r * x2 + t, s * r * x3 + t);
  EXPECT_NEAR(e1.energy, e0.energy, 1e-12);
  // Gradient rotates and scales as 1/s; Hessian as R H R^T / s^2.
  EXPECT_LT((e1.gradient - r * e0.gradient / s).norm(), 1e-12);
  EXPECT_LT((e1.hessian - r * e0.hessian * r.transpose() / (s * s)).norm(), 1e-12);
  // Cyclic permutation leaves the energy unchanged.
  EXPECT_NEAR(vertex_energy(x2, x3, x1).energy, e0.energy, 1e-12);
}

}  // namespace
}  // namespace remesh::optimize

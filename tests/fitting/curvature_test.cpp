// §12.8: the §3 formulas fed with exact derivatives reproduce exact H, K (1e-12).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "core/fitting/curvature.h"

namespace remesh::fitting {
namespace {

struct Implicit {
  std::function<Vec3(const Vec3&)> grad;
  std::function<Eigen::Matrix3d(const Vec3&)> hess;
};

// Exact height-function derivatives at x0 in the frame (t1, t2, w) by implicit
// differentiation of F(x0 + u t1 + v t2 + f w) = 0 (needs w . grad F > 0).
HeightDerivatives implicit_derivatives(const Implicit& F, const Vec3& x0, const Vec3& t1,
                                       const Vec3& t2, const Vec3& w) {
  Eigen::Matrix3d R;
  R << t1, t2, w;
  const Vec3 g = R.transpose() * F.grad(x0);
  const Eigen::Matrix3d Hl = R.transpose() * F.hess(x0) * R;
  HeightDerivatives d;
  d.fu = -g[0] / g[2];
  d.fv = -g[1] / g[2];
  d.fuu = -(Hl(0, 0) + 2 * Hl(0, 2) * d.fu + Hl(2, 2) * d.fu * d.fu) / g[2];
  d.fuv = -(Hl(0, 1) + Hl(0, 2) * d.fv + Hl(1, 2) * d.fu + Hl(2, 2) * d.fu * d.fv) / g[2];
  d.fvv = -(Hl(1, 1) + 2 * Hl(1, 2) * d.fv + Hl(2, 2) * d.fv * d.fv) / g[2];
  return d;
}

// A random frame whose w is tilted from n by up to ~50 degrees.
void tilted_frame(std::mt19937& rng, const Vec3& n, Vec3& t1, Vec3& t2, Vec3& w) {
  std::uniform_real_distribution<double> U(-1, 1);
  Vec3 r(U(rng), U(rng), U(rng));
  w = (n + 0.8 * (r - r.dot(n) * n).normalized() * std::abs(U(rng))).normalized();
  Vec3 e(U(rng), U(rng), U(rng));
  t1 = (e - e.dot(w) * w).normalized();
  t2 = w.cross(t1);
}

struct Case {
  const char* name;
  Implicit F;
  std::function<Vec3(std::mt19937&)> point;  // random surface point
  std::function<std::array<double, 2>(const Vec3&)> HK;
  std::function<std::array<double, 2>(const Vec3&)> k12;  // k1 >= k2
};

void check(const Case& c) {
  std::mt19937 rng(42);
  double eH = 0, eK = 0, ek = 0, en = 0;
  for (int it = 0; it < 200; ++it) {
    const Vec3 x = c.point(rng);
    const Vec3 n = c.F.grad(x).normalized();
    Vec3 t1, t2, w;
    tilted_frame(rng, n, t1, t2, w);
    const HeightDerivatives d = implicit_derivatives(c.F, x, t1, t2, w);
    const GlobalCurvature g = curvature_in_frame(d, t1, t2, w);
    const auto hk = c.HK(x);
    const auto k = c.k12(x);
    eH = std::max(eH, std::abs(g.H - hk[0]));
    eK = std::max(eK, std::abs(g.K - hk[1]));
    ek = std::max({ek, std::abs(g.k1 - k[0]), std::abs(g.k2 - k[1])});
    en = std::max(en, (g.normal - n).norm());
    EXPECT_NEAR(g.d1.dot(g.normal), 0, 1e-12);
    EXPECT_NEAR(g.d1.norm(), 1, 1e-12);
    EXPECT_NEAR(g.d2.dot(g.d1), 0, 1e-12);
  }
  std::printf("  %-8s |dH| %.1e  |dK| %.1e  |dk| %.1e  |dn| %.1e\n", c.name, eH, eK, ek, en);
  EXPECT_LT(eH, 1e-12) << c.name;
  EXPECT_LT(eK, 1e-12) << c.name;
  EXPECT_LT(ek, 1e-7) << c.name;  // sqrt(H^2-K) amplifies rounding near umbilics
  EXPECT_LT(en, 1e-12) << c.name;
}

Vec3 random_dir(std::mt19937& rng) {
  std::normal_distribution<double> N;
  return Vec3(N(rng), N(rng), N(rng)).normalized();
}

TEST(Curvature, ExactDerivativesSphere) {
  const double r = 1.7;
  check({"sphere",
         {[](const Vec3& x) { return Vec3(2 * x); },
          [](const Vec3&) { return Eigen::Matrix3d(2 * Eigen::Matrix3d::Identity()); }},
         [r](std::mt19937& g) { return Vec3(r * random_dir(g)); },
         [r](const Vec3&) { return std::array<double, 2>{-1 / r, 1 / (r * r)}; },
         [r](const Vec3&) { return std::array<double, 2>{-1 / r, -1 / r}; }});
}

TEST(Curvature, ExactDerivativesCylinder) {
  const double r = 0.6;
  check({"cylinder",
         {[](const Vec3& x) { return Vec3(2 * x[0], 2 * x[1], 0); },
          [](const Vec3&) { return Eigen::Matrix3d(Eigen::Vector3d(2, 2, 0).asDiagonal()); }},
         [r](std::mt19937& g) {
           std::uniform_real_distribution<double> U(0, 2 * M_PI);
           const double a = U(g);
           return Vec3(r * std::cos(a), r * std::sin(a), U(g));
         },
         [r](const Vec3&) { return std::array<double, 2>{-0.5 / r, 0.0}; },
         [r](const Vec3&) { return std::array<double, 2>{0.0, -1 / r}; }});
  // principal direction of k1 = 0 is the axis
  const Vec3 x(r, 0, 0), t1(0, 1, 0), t2(0, 0, 1), w(1, 0, 0);
  const HeightDerivatives d{0, 0, -1 / r, 0, 0};
  const GlobalCurvature g = curvature_in_frame(d, t1, t2, w);
  EXPECT_NEAR(std::abs(g.d1.z()), 1, 1e-14);
  EXPECT_NEAR(g.H, -0.5 / r, 1e-15);
}

TEST(Curvature, ExactDerivativesSaddle) {
  // F = z - x y; the Monge patch z = xy has K = -1/l^4, H = -xy/l^3, l^2 = 1 + x^2 + y^2.
  check({"saddle",
         {[](const Vec3& x) { return Vec3(-x[1], -x[0], 1); },
          [](const Vec3&) {
            Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
            H(0, 1) = H(1, 0) = -1;
            return H;
          }},
         [](std::mt19937& g) {
           std::uniform_real_distribution<double> U(-1.5, 1.5);
           const double x = U(g), y = U(g);
           return Vec3(x, y, x * y);
         },
         [](const Vec3& p) {
           const double l2 = 1 + p[0] * p[0] + p[1] * p[1];
           return std::array<double, 2>{-p[0] * p[1] / std::pow(l2, 1.5), -1 / (l2 * l2)};
         },
         [](const Vec3& p) {
           const double l2 = 1 + p[0] * p[0] + p[1] * p[1];
           const double H = -p[0] * p[1] / std::pow(l2, 1.5), K = -1 / (l2 * l2);
           const double s = std::sqrt(H * H - K);
           return std::array<double, 2>{H + s, H - s};
         }});
}

TEST(Curvature, ExactDerivativesTorus) {
  const double R = 1, r = 0.3;
  check({"torus",
         {[R](const Vec3& x) {
            const double rho = std::hypot(x[0], x[1]);
            const double s = 2 * (rho - R) / rho;
            return Vec3(s * x[0], s * x[1], 2 * x[2]);
          },
          [R](const Vec3& x) {
            const double rho = std::hypot(x[0], x[1]);
            Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
            const double a = 2 * (rho - R) / rho, b = 2 * R / (rho * rho * rho);
            H(0, 0) = a + b * x[0] * x[0];
            H(1, 1) = a + b * x[1] * x[1];
            H(0, 1) = H(1, 0) = b * x[0] * x[1];
            H(2, 2) = 2;
            return H;
          }},
         [R, r](std::mt19937& g) {
           std::uniform_real_distribution<double> U(0, 2 * M_PI);
           const double u = U(g), v = U(g);
           return Vec3((R + r * std::cos(v)) * std::cos(u), (R + r * std::cos(v)) * std::sin(u),
                       r * std::sin(v));
         },
         [R, r](const Vec3& x) {
           const double cv = (std::hypot(x[0], x[1]) - R) / r;
           return std::array<double, 2>{-0.5 * (1 / r + cv / (R + r * cv)),
                                        cv / (r * (R + r * cv))};
         },
         [R, r](const Vec3& x) {
           const double cv = (std::hypot(x[0], x[1]) - R) / r;
           const double a = -1 / r, b = -cv / (R + r * cv);
           return std::array<double, 2>{std::max(a, b), std::min(a, b)};
         }});
}

}  // namespace
}  // namespace remesh::fitting

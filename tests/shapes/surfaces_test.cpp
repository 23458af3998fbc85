// Reference surfaces: hyper-dual derivatives vs closed forms, Goldman curvatures vs the closed
// forms of docs/ALGORITHMS.md §10.1-10.3, closest points.

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/shapes/hyper_dual.h"
#include "core/shapes/implicit_surface.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh::shapes {
namespace {

constexpr double kPi = M_PI;

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Vec3(n(rng), n(rng), n(rng)).normalized();
}

TEST(HyperDual, DerivativesOfAProductAndQuotient) {
  // f = x^2 y / z + sqrt(x y z) at (1.3, 0.7, 2.1).
  const auto f = [](const auto& x) {
    using std::sqrt;
    return x[0] * x[0] * x[1] / x[2] + sqrt(x[0] * x[1] * x[2]);
  };
  const Vec3 p(1.3, 0.7, 2.1);
  const auto d = derivatives3(f, p);
  const double x = p[0], y = p[1], z = p[2], s = std::sqrt(x * y * z);
  EXPECT_NEAR(d.value, x * x * y / z + s, 1e-14);
  EXPECT_NEAR(d.gradient[0], 2 * x * y / z + y * z / (2 * s), 1e-13);
  EXPECT_NEAR(d.gradient[2], -x * x * y / (z * z) + x * y / (2 * s), 1e-13);
  EXPECT_NEAR(d.hessian(0, 0), 2 * y / z - y * y * z * z / (4 * s * s * s), 1e-13);
  EXPECT_NEAR(d.hessian(0, 1), 2 * x / z + z / (2 * s) - x * y * z * z / (4 * s * s * s), 1e-13);
  EXPECT_NEAR(d.hessian(2, 2), 2 * x * x * y / (z * z * z) - x * x * y * y / (4 * s * s * s),
              1e-13);
  EXPECT_TRUE(gradient3(f, p).isApprox(d.gradient, 1e-15));
  const HyperDual t(0.4, 1, 1, 0);
  EXPECT_NEAR(sin(t).d, -std::sin(0.4), 1e-15);
  EXPECT_NEAR(cos(t).b, -std::sin(0.4), 1e-15);
}

TEST(ReferenceSurfaces, DerivativesMatchClosedForms) {
  std::mt19937 rng(7);
  const Sphere sphere(1.7);
  const Torus torus(1.0, 0.3);
  const Ellipsoid ell(1.0, 2.0, 3.0);
  for (int k = 0; k < 50; ++k) {
    const Vec3 x = 1.5 * random_unit(rng) * (0.5 + (k % 5) * 0.2);
    // Sphere
    const Vec3 u = x.normalized();
    EXPECT_TRUE(sphere.gradient(x).isApprox(u, 1e-14));
    const Eigen::Matrix3d hs = (Eigen::Matrix3d::Identity() - u * u.transpose()) / x.norm();
    EXPECT_LT((sphere.hessian(x) - hs).norm(), 1e-13);
    // Torus
    const double rho = std::hypot(x[0], x[1]), R = 1.0;
    const Vec3 gt(2 * x[0] * (1 - R / rho), 2 * x[1] * (1 - R / rho), 2 * x[2]);
    Eigen::Matrix3d ht = Eigen::Matrix3d::Zero();
    const double r3 = rho * rho * rho;
    ht(0, 0) = 2 * (1 - R / rho) + 2 * R * x[0] * x[0] / r3;
    ht(1, 1) = 2 * (1 - R / rho) + 2 * R * x[1] * x[1] / r3;
    ht(0, 1) = ht(1, 0) = 2 * R * x[0] * x[1] / r3;
    ht(2, 2) = 2;
    EXPECT_NEAR(torus.value(x), std::pow(rho - R, 2) + x[2] * x[2] - 0.09, 1e-14);
    EXPECT_LT((torus.gradient(x) - gt).norm(), 1e-12);
    EXPECT_LT((torus.hessian(x) - ht).norm(), 1e-11);
    // Ellipsoid
    EXPECT_LT((ell.gradient(x) - Vec3(2 * x[0], 2 * x[1] / 4, 2 * x[2] / 9)).norm(), 1e-14);
    EXPECT_LT((ell.hessian(x) - Vec3(2, 0.5, 2.0 / 9).asDiagonal().toDenseMatrix()).norm(), 1e-14);
  }
}

TEST(ReferenceSurfaces, HarmonicDerivativesMatchFiniteDifferences) {
  const HarmonicSurface s(0.5);
  std::mt19937 rng(3);
  const double h = 1e-5;
  for (int k = 0; k < 20; ++k) {
    const Vec3 x = 1.1 * random_unit(rng);
    // Closed-form value.
    const double n = x.norm();
    EXPECT_NEAR(s.value(x), n - 1 - 0.5 * (x[0] * x[0] - x[1] * x[1]) * x[2] / (n * n * n), 1e-15);
    for (int i = 0; i < 3; ++i) {
      const Vec3 e = h * Vec3::Unit(i);
      EXPECT_NEAR(s.gradient(x)[i], (s.value(x + e) - s.value(x - e)) / (2 * h), 1e-8);
      const Vec3 col = (s.gradient(x + e) - s.gradient(x - e)) / (2 * h);
      EXPECT_LT((s.hessian(x).col(i) - col).norm(), 1e-7);
    }
  }
  // Parametrization: X is on the surface, its derivatives match finite differences.
  for (double t = 0.2; t < 3.0; t += 0.37)
    for (double p = 0.1; p < 6.2; p += 0.71) {
      const auto P = s.patch(t, p);
      EXPECT_LT(std::abs(s.value(P.x)), 1e-15);
      EXPECT_LT((P.x - s.parametrization(t, p)).norm(), 1e-15);
      const auto X = [&](double a, double b) { return s.parametrization(a, b); };
      EXPECT_LT((P.x_t - (X(t + h, p) - X(t - h, p)) / (2 * h)).norm(), 1e-8);
      EXPECT_LT((P.x_p - (X(t, p + h) - X(t, p - h)) / (2 * h)).norm(), 1e-8);
      EXPECT_LT((P.x_tp - (s.patch(t, p + h).x_t - s.patch(t, p - h).x_t) / (2 * h)).norm(), 1e-7);
      EXPECT_LT((P.x_tt - (s.patch(t + h, p).x_t - s.patch(t - h, p).x_t) / (2 * h)).norm(), 1e-7);
      EXPECT_LT((P.x_pp - (s.patch(t, p + h).x_p - s.patch(t, p - h).x_p) / (2 * h)).norm(), 1e-7);
    }
}

TEST(Curvatures, Sphere) {
  for (double r : {0.5, 1.0, 3.0}) {
    const Sphere s(r);
    for (const Vec3& p : {Vec3(1, 2, 3), Vec3(-0.1, 0.02, 0.3), Vec3(0, 0, -5)}) {
      EXPECT_NEAR(s.mean_curvature(p), -1.0 / r, 1e-12);
      EXPECT_NEAR(s.gauss_curvature(p), 1.0 / (r * r), 1e-12);
      EXPECT_LT((s.normal(p) - p.normalized()).norm(), 1e-15);
    }
  }
}

TEST(Curvatures, TorusMatchesSection10_1) {
  const double R = 1.0, r = 0.3;
  const Torus s(R, r);
  for (double u = 0.1; u < 2 * kPi; u += 0.53)
    for (double v = 0.0; v < 2 * kPi; v += 0.29) {
      const Vec3 n(std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v));
      const Vec3 x = Vec3(R * std::cos(u), R * std::sin(u), 0) + r * n;
      const Vec3 p = x + 0.05 * std::sin(3 * v + u) * n;  // off the surface along the normal
      const double H = -0.5 * (1 / r + std::cos(v) / (R + r * std::cos(v)));
      const double K = std::cos(v) / (r * (R + r * std::cos(v)));
      EXPECT_NEAR(s.mean_curvature(p), H, 1e-10) << u << " " << v;
      EXPECT_NEAR(s.gauss_curvature(p), K, 1e-10) << u << " " << v;
      EXPECT_LT((s.normal(p) - n).norm(), 1e-12);
      EXPECT_LT((s.closest_point(p) - x).norm(), 1e-14);
    }
}

TEST(Curvatures, EllipsoidMatchesSection10_2) {
  for (const Vec3& abc : {Vec3(1, 2, 3), Vec3(1.5, 2, 8)}) {
    const Ellipsoid s(abc[0], abc[1], abc[2]);
    const double a2 = abc[0] * abc[0], b2 = abc[1] * abc[1], c2 = abc[2] * abc[2];
    for (double t = 0.05; t < kPi; t += 0.31)
      for (double p = 0.0; p < 2 * kPi; p += 0.47) {
        const Vec3 x = *s.radial_point(t, p);
        ASSERT_LT(std::abs(s.value(x)), 1e-14);
        const double sq =
            x[0] * x[0] / (a2 * a2) + x[1] * x[1] / (b2 * b2) + x[2] * x[2] / (c2 * c2);
        const double K = 1 / (a2 * b2 * c2 * sq * sq);
        const double H = (x.squaredNorm() - a2 - b2 - c2) / (2 * a2 * b2 * c2 * std::pow(sq, 1.5));
        EXPECT_NEAR(s.mean_curvature(x), H, 1e-10);
        EXPECT_NEAR(s.gauss_curvature(x), K, 1e-10);
        EXPECT_LT(H, 0.0);
        const Vec3 n = Vec3(x[0] / a2, x[1] / b2, x[2] / c2).normalized();
        EXPECT_LT((s.normal(x) - n).norm(), 1e-13);
      }
  }
}

TEST(Curvatures, HarmonicMatchesParametricFormulas) {
  for (double eps : {0.0, 0.5, 1.2}) {
    const HarmonicSurface s(eps);
    double max_dh = 0, max_dk = 0;
    for (double t = 0.15; t < kPi - 0.1; t += 0.13)
      for (double p = 0.0; p < 2 * kPi; p += 0.23) {
        const auto P = s.patch(t, p);
        const Vec3 n = P.x_t.cross(P.x_p).normalized();
        const double E = P.x_t.dot(P.x_t), F = P.x_t.dot(P.x_p), G = P.x_p.dot(P.x_p);
        const double L = P.x_tt.dot(n), M = P.x_tp.dot(n), N = P.x_pp.dot(n);
        const double K = (L * N - M * M) / (E * G - F * F);
        const double H = (E * N - 2 * F * M + G * L) / (2 * (E * G - F * F));
        max_dh = std::max(max_dh, std::abs(s.mean_curvature(P.x) - H));
        max_dk = std::max(max_dk, std::abs(s.gauss_curvature(P.x) - K));
        EXPECT_LT((s.normal(P.x) - n).norm(), 1e-12);
        if (eps == 0.0) {
          EXPECT_NEAR(H, -1.0, 1e-12);
        }
      }
    EXPECT_LT(max_dh, 1e-10) << "eps " << eps;
    EXPECT_LT(max_dk, 1e-10) << "eps " << eps;
  }
}

// |F(cp)|/|grad F(cp)| <= 1e-12 and p - cp parallel to the normal at cp.
void expect_closest(const ImplicitSurface& s, const Vec3& p) {
  const Vec3 q = s.closest_point(p);
  const Vec3 g = s.gradient(q);
  EXPECT_LE(std::abs(s.value(q)) / g.norm(), 1e-12 * std::max(1.0, q.norm())) << s.spec();
  const Vec3 d = p - q;
  EXPECT_LE(d.cross(g.normalized()).norm(), 1e-10 * std::max(1e-3, d.norm())) << s.spec();
}

TEST(ClosestPoint, AllSurfacesSatisfyTheOptimalityConditions) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ang(0.05, kPi - 0.05), az(0.0, 2 * kPi), off(-0.25, 0.25);
  const Sphere sphere(1.3);
  const Ellipsoid ell(1, 2, 3);
  const HarmonicSurface harm(0.5);
  const Torus torus(1, 0.3);
  for (int k = 0; k < 200; ++k) {
    const double t = ang(rng), p = az(rng);
    for (const ImplicitSurface* s :
         {static_cast<const ImplicitSurface*>(&sphere), static_cast<const ImplicitSurface*>(&ell),
          static_cast<const ImplicitSurface*>(&harm)}) {
      const Vec3 x = *s->radial_point(t, p);
      expect_closest(*s, x + off(rng) * random_unit(rng));
    }
    const Vec3 x(std::cos(p) * (1 + 0.3 * std::cos(2 * t)),
                 std::sin(p) * (1 + 0.3 * std::cos(2 * t)), 0.3 * std::sin(2 * t));
    expect_closest(torus, x + 0.2 * off(rng) * random_unit(rng));
  }
}

TEST(ClosestPoint, GenericMethodAgreesWithClosedForms) {
  std::mt19937 rng(5);
  const Sphere sphere(2.0);
  const Torus torus(1, 0.3);
  for (int k = 0; k < 100; ++k) {
    const Vec3 u = random_unit(rng);
    const Vec3 ps = 2.0 * u * (0.8 + 0.004 * k);
    EXPECT_LT((generic_closest_point(sphere, ps) - sphere.closest_point(ps)).norm(), 1e-13);
    const Vec3 c = Vec3(u[0], u[1], 0).normalized();
    const Vec3 pt = c + 0.3 * (0.6 + 0.008 * k) * (std::cos(k) * c + std::sin(k) * Vec3::UnitZ());
    EXPECT_LT((generic_closest_point(torus, pt) - torus.closest_point(pt)).norm(), 1e-13);
  }
}

TEST(ClosestPoint, EllipsoidAgreesWithTheOneDimensionalRoot) {
  // x_i = a_i^2 p_i/(a_i^2 + t) with sum (a_i p_i/(a_i^2 + t))^2 = 1 (t > 0 outside).
  const Vec3 a(1, 2, 3);
  const Ellipsoid s(a[0], a[1], a[2]);
  std::mt19937 rng(9);
  for (int k = 0; k < 50; ++k) {
    const Vec3 p = *s.radial_point(0.2 + 0.05 * k, 0.3 * k) * 1.2 + 0.1 * random_unit(rng);
    ASSERT_GT(s.value(p), 0.0);
    const auto g = [&](double t) {
      double sum = 0;
      for (int i = 0; i < 3; ++i) sum += std::pow(a[i] * p[i] / (a[i] * a[i] + t), 2);
      return sum - 1;
    };
    double lo = 0, hi = 100;
    for (int it = 0; it < 200; ++it) (g(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    const double t = 0.5 * (lo + hi);
    Vec3 x;
    for (int i = 0; i < 3; ++i) x[i] = a[i] * a[i] * p[i] / (a[i] * a[i] + t);
    EXPECT_LT((s.closest_point(p) - x).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace remesh::shapes

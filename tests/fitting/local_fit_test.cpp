// §12.1: WLS fit exactness on polynomial data and degree reduction.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "core/fitting/local_fit.h"

namespace remesh::fitting {
namespace {

double factorial(int n) { return n <= 1 ? 1.0 : n * factorial(n - 1); }

struct Sample {
  std::vector<double> u, v, f, w, gamma;
};

Sample random_stencil(std::mt19937& rng, int m, double rho) {
  Sample s;
  std::uniform_real_distribution<double> U(0, 1);
  for (int i = 0; i < m; ++i) {
    const double r = rho * std::sqrt(0.05 + 0.95 * U(rng)), a = 2 * M_PI * U(rng);
    s.u.push_back(r * std::cos(a));
    s.v.push_back(r * std::sin(a));
    s.gamma.push_back(0.5 + 0.5 * U(rng));
  }
  return s;
}

// Max scaled error |c - exact| rho^{j+k} / max|f| over all coefficients.
double exactness_error(int d, bool interp, bool safeguard, double rho, unsigned seed,
                       int* deg_out) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  const int n = num_coeffs(d);
  std::vector<double> exact(n);
  for (int i = 0; i < n; ++i) exact[i] = U(rng);
  if (interp) exact[0] = 0;
  Sample s = random_stencil(rng, 2 * n + 3, rho);
  const int m = static_cast<int>(s.u.size());
  s.w.resize(m + 1);
  compute_weights(s.u.data(), s.v.data(), s.gamma.data(), m, d, s.w.data());
  double fmax = 0;
  for (int i = 0; i < m; ++i) {
    s.f.push_back(eval_height(exact.data(), d, s.u[i], s.v[i]));
    fmax = std::max(fmax, std::abs(s.f.back()));
  }
  int rows = m;
  if (!interp) {
    s.u.push_back(0);
    s.v.push_back(0);
    s.f.push_back(exact[0]);
    s.w[m] = 1.0 / std::pow(1e-2, 0.5 * d);
    fmax = std::max(fmax, std::abs(exact[0]));
    ++rows;
  }
  LocalFit lf;
  lf.factor(s.u.data(), s.v.data(), s.w.data(), rows, d, interp);
  std::vector<double> c(n);
  *deg_out = lf.solve(s.f.data(), safeguard, c.data());
  double err = 0;
  for (int i = 0; i < n; ++i) {
    const auto [j, k] = monomial_exponents(i);
    err = std::max(err, std::abs(c[i] - exact[i]) * std::pow(rho, j + k) / fmax);
  }
  return err;
}

TEST(LocalFit, MonomialOrdering) {
  EXPECT_EQ(monomial_exponents(0), (std::array<int, 2>{0, 0}));
  EXPECT_EQ(monomial_exponents(1), (std::array<int, 2>{1, 0}));
  EXPECT_EQ(monomial_exponents(2), (std::array<int, 2>{0, 1}));
  EXPECT_EQ(monomial_exponents(3), (std::array<int, 2>{2, 0}));
  EXPECT_EQ(monomial_exponents(4), (std::array<int, 2>{1, 1}));
  EXPECT_EQ(monomial_exponents(5), (std::array<int, 2>{0, 2}));
  EXPECT_EQ(monomial_exponents(9), (std::array<int, 2>{0, 3}));
  EXPECT_EQ(monomial_exponents(27), (std::array<int, 2>{0, 6}));
  const double c[6] = {1, 2, 3, 4, 5, 6};  // 1 + 2u + 3v + 4u^2/2 + 5uv + 6v^2/2
  EXPECT_DOUBLE_EQ(eval_height(c, 2, 0.5, -2), 1 + 1 - 6 + 0.5 - 5 + 12);
  (void)factorial;
}

TEST(LocalFit, PolynomialReproduction) {
  std::printf("  d  mode    rho     max scaled err  (20 seeds, safeguard on for rho<1)\n");
  for (int d = 1; d <= 6; ++d) {
    const double tol = d <= 4 ? 1e-9 : 1e-6;
    for (bool interp : {true, false}) {
      for (double rho : {1.0, 0.1, 0.01}) {
        double worst = 0;
        for (unsigned seed = 1; seed <= 20; ++seed) {
          int deg = 0;
          const double e = exactness_error(d, interp, rho < 1, rho, seed * 7919 + d, &deg);
          EXPECT_EQ(deg, d) << "d=" << d << " rho=" << rho << " seed=" << seed;
          worst = std::max(worst, e);
        }
        std::printf("  %d  %-6s  %-6g  %.2e\n", d, interp ? "interp" : "approx", rho, worst);
        EXPECT_LT(worst, tol) << "d=" << d << " interp=" << interp << " rho=" << rho;
      }
    }
  }
}

TEST(LocalFit, CollinearSamplesReduceDegree) {
  std::vector<double> u, v, f, g, w(40);
  for (int i = 1; i <= 20; ++i) {
    const double t = (i % 2 ? 1 : -1) * 0.05 * i;
    u.push_back(t);
    v.push_back(2 * t);
    f.push_back(t * t);
    g.push_back(1);
  }
  for (int d = 1; d <= 6; ++d) {
    compute_weights(u.data(), v.data(), g.data(), 20, d, w.data());
    LocalFit lf;
    const int dr = lf.factor(u.data(), v.data(), w.data(), 20, d, true);
    double c[kMaxCoeffs];
    const int dout = lf.solve(f.data(), true, c);
    EXPECT_LT(dr, d);
    EXPECT_LE(dout, dr);
    for (int i = 0; i < num_coeffs(d); ++i) EXPECT_TRUE(std::isfinite(c[i]));
  }
}

TEST(LocalFit, TooFewPointsFlatOrReduced) {
  const double u[3] = {1, 0, -1}, v[3] = {0, 1, 0}, f[3] = {0.1, 0.2, 0.3};
  const double w[3] = {1, 1, 1};
  LocalFit lf;
  double c[kMaxCoeffs];
  EXPECT_EQ(lf.factor(u, v, w, 0, 3, true), 0);
  EXPECT_EQ(lf.solve(f, true, c), 0);
  EXPECT_EQ(lf.factor(u, v, w, 1, 2, true), 0);  // 1 point < 2 unknowns at d = 1
  EXPECT_EQ(lf.factor(u, v, w, 3, 4, true), 1);  // 3 points: only a plane (2 unknowns)
  EXPECT_EQ(lf.solve(f, true, c), 1);
  EXPECT_EQ(lf.factor(u, v, w, 3, 2, false), 1);  // approximating: 3 unknowns at d = 1
}

TEST(LocalFit, SafeguardDowngradesOscillatingData) {
  // Noisy data at degree 4: the guard detects that the cubic/quadratic blocks are driven by
  // the higher-degree terms and lowers the degree.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1, 1);
  Sample s = random_stencil(rng, 30, 1.0);
  s.w.resize(30);
  compute_weights(s.u.data(), s.v.data(), s.gamma.data(), 30, 4, s.w.data());
  for (int i = 0; i < 30; ++i) s.f.push_back(0.05 * (s.u[i] * s.u[i]) + (i % 2 ? 0.3 : -0.3));
  LocalFit lf;
  ASSERT_EQ(lf.factor(s.u.data(), s.v.data(), s.w.data(), 30, 4, true), 4);
  double c[kMaxCoeffs];
  const int off = lf.solve(s.f.data(), false, c);
  const int on = lf.solve(s.f.data(), true, c);
  EXPECT_EQ(off, 4);
  EXPECT_LT(on, 4);
}

}  // namespace
}  // namespace remesh::fitting

// GFD Laplace-Beltrami operator (docs/ALGORITHMS.md §11.2): exactness on polynomials in the graph
// setting, L x = M n on spheres with convergence under refinement.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <random>
#include <vector>

#include "core/evolve/laplace_beltrami.h"
#include "core/fitting/local_fit.h"
#include "core/shapes/generators.h"
#include "tests/evolve/evolve_test_util.h"

namespace remesh::evolve {
namespace {

// Laplace-Beltrami of phi on the graph (u, v, f(u, v)) at the origin, from the divergence
// form (1/sqrt g) d_i(sqrt g g^ij d_j phi) by central differences of the analytic flux.
double divergence_form_lb(const double geom[5], const std::function<double(int, double, double)>& dphi) {
  auto fu = [&](double u, double v) { return geom[0] + geom[2] * u + geom[3] * v; };
  auto fv = [&](double u, double v) { return geom[1] + geom[3] * u + geom[4] * v; };
  auto flux = [&](int comp, double u, double v) {
    const double a = fu(u, v), b = fv(u, v);
    const double l2 = 1 + a * a + b * b, sg = std::sqrt(l2);
    const double pu = dphi(0, u, v), pv = dphi(1, u, v);
    const double guu = 1 - a * a / l2, guv = -a * b / l2, gvv = 1 - b * b / l2;
    return comp == 0 ? sg * (guu * pu + guv * pv) : sg * (guv * pu + gvv * pv);
  };
  const double e = 1e-4;
  const double div = (flux(0, e, 0) - flux(0, -e, 0)) / (2 * e) +
                     (flux(1, 0, e) - flux(1, 0, -e)) / (2 * e);
  const double a = geom[0], b = geom[1];
  return div / std::sqrt(1 + a * a + b * b);
}

TEST(GfdLaplaceRow, ExactOnPolynomialsWithGraphMetric) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1, 1);
  for (int d = 2; d <= 5; ++d) {
    for (int trial = 0; trial < 5; ++trial) {
      const double rho = trial % 2 ? 0.05 : 1.0;
      const int m = 2 * fitting::num_unknowns(d, true) + 3;
      std::vector<double> u(m), v(m), w(m), gamma(m, 1.0), alpha(m);
      for (int k = 0; k < m; ++k) {
        u[k] = rho * U(rng);
        v[k] = rho * U(rng);
      }
      fitting::compute_weights(u.data(), v.data(), gamma.data(), m, d, w.data());
      const double geom[5] = {0.3 * U(rng), 0.3 * U(rng), U(rng), U(rng), U(rng)};
      // phi = random polynomial of degree d in (u, v), factorial basis.
      std::vector<double> c(fitting::num_coeffs(d));
      for (auto& x : c) x = U(rng);
      auto phi = [&](double uu, double vv) { return fitting::eval_height(c.data(), d, uu, vv); };
      auto dphi = [&](int comp, double uu, double vv) {
        const double e = 1e-6;
        return comp == 0 ? (phi(uu + e, vv) - phi(uu - e, vv)) / (2 * e)
                         : (phi(uu, vv + e) - phi(uu, vv - e)) / (2 * e);
      };
      for (bool interp : {true, false}) {
        const int deg = gfd_laplace_row(u.data(), v.data(), w.data(), m, d, interp, 1e3, geom,
                                        true, alpha.data());
        ASSERT_EQ(deg, d);
        double lb = 0;
        for (int k = 0; k < m; ++k) lb += alpha[k] * (phi(u[k], v[k]) - phi(0, 0));
        // Exact graph formula with the polynomial's derivatives (factorial basis).
        const double a = geom[0], b = geom[1], l2 = 1 + a * a + b * b;
        const double guu = 1 - a * a / l2, guv = -a * b / l2, gvv = 1 - b * b / l2;
        const double kappa = guu * geom[2] + 2 * guv * geom[3] + gvv * geom[4];
        const double exact = guu * c[3] + 2 * guv * c[4] + gvv * c[5] -
                             kappa * (a * c[1] + b * c[2]) / l2;
        const double scale = 1 + std::abs(exact);
        EXPECT_NEAR(lb, exact, 1e-7 * scale / (rho * rho)) << "d=" << d << " rho=" << rho;
        // Independent check of the formula itself (divergence form, finite differences).
        const double div = divergence_form_lb(geom, dphi);
        EXPECT_NEAR(exact, div, 1e-5 * scale) << "d=" << d;
      }
    }
  }
}

TEST(LaplaceBeltrami, ExactOnPolynomialsOnJitteredPlane) {
  for (int d = 2; d <= 4; ++d) {
    const TriMesh mesh = testing::plane_patch(8, 0.1, 0.25, 3);
    fitting::FitOptions fo;
    fo.degree = d;
    const fitting::SurfaceFitter fitter(mesh, fo);
    const auto lb = laplace_beltrami(fitter);
    // phi = x^d + x y^(d-1) + y^2: Delta phi = d(d-1) x^(d-2) + (d-1)(d-2) x y^(d-3) + 2.
    const int n = static_cast<int>(mesh.n_vertices());
    Eigen::VectorXd phi(n), exact(n);
    for (int i = 0; i < n; ++i) {
      const Vec3 p = mesh.point(VertexHandle(i));
      const double x = p.x(), y = p.y();
      phi[i] = std::pow(x, d) + x * std::pow(y, d - 1) + y * y;
      exact[i] = d * (d - 1) * std::pow(x, d - 2) + (d - 1) * (d - 2) * x * std::pow(y, std::max(d - 3, 0)) + 2;
    }
    const Eigen::VectorXd got = lb.L * phi;
    int checked = 0;
    double err = 0;
    for (int i = 0; i < n; ++i) {
      const Vec3 p = mesh.point(VertexHandle(i));
      if (p.head<2>().norm() > 0.4 || fitter.fit(VertexHandle(i)).degree_used < d) continue;
      err = std::max(err, std::abs(got[i] - exact[i]));
      ++checked;
    }
    EXPECT_GT(checked, 30);
    EXPECT_LT(err, 1e-7) << "d=" << d;
  }
}

TEST(LaplaceBeltrami, SphereCoordinatesGiveMeanCurvatureNormalAndConverge) {
  const double r = 2.0;
  for (int d = 2; d <= 4; ++d) {
    std::vector<double> h, err;
    for (int level = 2; level <= 5; ++level) {
      const TriMesh mesh = shapes::icosphere(level, r);
      fitting::FitOptions fo;
      fo.degree = d;
      const auto lb = laplace_beltrami(mesh, fo);
      EXPECT_EQ(lb.stats.fallback_rows, 0);
      const Eigen::MatrixX3d X = testing::positions(mesh);
      const Eigen::MatrixX3d LX = lb.L * X;
      // M n = -(2/r) x/r.
      const double e = (LX + (2.0 / (r * r)) * X).rowwise().norm().maxCoeff();
      h.push_back(testing::mean_edge(mesh));
      err.push_back(e);
    }
    const auto orders = testing::orders(h, err);
    std::printf("  d=%d  |LX - Mn|_max:", d);
    for (size_t k = 0; k < err.size(); ++k) std::printf(" %.2e", err[k]);
    std::printf("   orders:");
    for (double o : orders) std::printf(" %.2f", o);
    std::printf("\n");
    // Curvature-type quantity: O(h^{d-1}) (even degrees may superconverge on icospheres).
    EXPECT_GE(orders.back(), d - 1 - 0.3) << "d=" << d;
    EXPECT_LT(err.back(), 0.05);
  }
}

}  // namespace
}  // namespace remesh::evolve

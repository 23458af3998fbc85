#include "core/fitting/curvature.h"

#include <algorithm>
#include <cmath>

namespace remesh::fitting {

LocalCurvature curvature_from_derivatives(const HeightDerivatives& g) {
  LocalCurvature r;
  const double a = g.fu, b = g.fv;
  const double l2 = 1 + a * a + b * b, l = std::sqrt(l2);
  r.normal = Eigen::Vector3d(-a, -b, 1) / l;
  r.K = (g.fuu * g.fvv - g.fuv * g.fuv) / (l2 * l2);
  r.H = ((1 + b * b) * g.fuu - 2 * a * b * g.fuv + (1 + a * a) * g.fvv) / (2 * l2 * l);
  const double disc = std::sqrt(std::max(r.H * r.H - r.K, 0.0));
  r.k1 = r.H + disc;
  r.k2 = r.H - disc;
  // Weingarten map S = I^-1 II (2x2, in parameter coordinates).
  const double E = 1 + a * a, F = a * b, G = 1 + b * b;
  const double L = g.fuu / l, M = g.fuv / l, N = g.fvv / l;
  const double idet = 1 / l2;  // EG - F^2 = l^2
  const double s11 = (G * L - F * M) * idet, s12 = (G * M - F * N) * idet;
  const double s21 = (E * M - F * L) * idet, s22 = (E * N - F * M) * idet;
  // Eigenvector for k1: rows of (S - k1 I) are orthogonal to it; use the larger row.
  const double r1x = s11 - r.k1, r1y = s12, r2x = s21, r2y = s22 - r.k1;
  const double n1 = r1x * r1x + r1y * r1y, n2 = r2x * r2x + r2y * r2y;
  double x = 1, y = 0;
  const double scale = std::max({std::abs(s11), std::abs(s12), std::abs(s21), std::abs(s22),
                                 1e-300});
  if (std::max(n1, n2) > 1e-20 * scale * scale && disc > 1e-10 * scale) {
    if (n1 >= n2) {
      x = -r1y;
      y = r1x;
    } else {
      x = -r2y;
      y = r2x;
    }
  }
  const Eigen::Vector3d tu(1, 0, a), tv(0, 1, b);
  Eigen::Vector3d d1 = x * tu + y * tv;
  d1 -= d1.dot(r.normal) * r.normal;
  const double nd = d1.norm();
  r.d1 = nd > 0 ? Eigen::Vector3d(d1 / nd) : Eigen::Vector3d(1, 0, 0);
  r.d2 = r.normal.cross(r.d1);
  return r;
}

GlobalCurvature curvature_in_frame(const HeightDerivatives& g, const Vec3& t1, const Vec3& t2,
                                   const Vec3& w) {
  const LocalCurvature l = curvature_from_derivatives(g);
  GlobalCurvature r;
  auto map = [&](const Eigen::Vector3d& x) -> Vec3 { return x[0] * t1 + x[1] * t2 + x[2] * w; };
  r.normal = map(l.normal);
  r.d1 = map(l.d1);
  r.d2 = map(l.d2);
  r.H = l.H;
  r.K = l.K;
  r.k1 = l.k1;
  r.k2 = l.k2;
  return r;
}

}  // namespace remesh::fitting

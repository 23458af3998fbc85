#include "core/quality/predicates.h"

#include <array>
#include <cmath>

// Expansion arithmetic after Shewchuk (1997): an expansion is a sum of doubles, stored in
// increasing magnitude, pairwise nonoverlapping, zero components removed; its sign is the sign
// of its largest (last) component. Every operation below is error-free, so the expansion of a
// determinant equals the determinant exactly. The file is compiled without floating-point
// contraction (core/quality/sources.cmake), which would break the error-free transformations.

namespace remesh::predicates {
namespace {

constexpr double kEpsilon = 0x1p-53;  // half an ulp of 1: the unit roundoff
// Shewchuk's stage-A bounds: |det - fl(det)| <= bound * permanent.
constexpr double kOrient2dBound = (3.0 + 16.0 * kEpsilon) * kEpsilon;
constexpr double kOrient3dBound = (7.0 + 56.0 * kEpsilon) * kEpsilon;

// x + y == a + b exactly, x = fl(a + b) (Knuth's TwoSum, no precondition on magnitudes).
inline void two_sum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

// x + y == a - b exactly, x = fl(a - b).
inline void two_diff(double a, double b, double& x, double& y) {
  x = a - b;
  const double bv = a - x;
  const double av = x + bv;
  y = (a - av) + (bv - b);
}

// x + y == a * b exactly, x = fl(a * b): the fused multiply-add rounds a*b - x exactly.
inline void two_product(double a, double b, double& x, double& y) {
  x = a * b;
  y = std::fma(a, b, -x);
}

// Expansions are written into caller-provided arrays large enough for the bound each
// function states; every function returns the number of components it wrote (0 for the
// expansion of zero) and reads only the components it was given.

int sign(const double* e, int n) { return n == 0 ? 0 : (e[n - 1] > 0 ? 1 : -1); }

// h = a - b exactly (at most two components).
int difference(double a, double b, double* h) {
  double x, y;
  two_diff(a, b, x, y);
  int n = 0;
  if (y != 0) h[n++] = y;
  if (x != 0) h[n++] = x;
  return n;
}

// h = e + f (Shewchuk's fast expansion sum with zero elimination, Two_Sum throughout): merge
// the components by magnitude, then carry a running sum through the merged sequence.
// h holds at most en + fn components and must not alias e or f.
int sum(const double* e, int en, const double* f, int fn, double* h) {
  int i = 0, j = 0, n = 0;
  auto next = [&]() {
    if (j >= fn || (i < en && std::abs(e[i]) < std::abs(f[j]))) return e[i++];
    return f[j++];
  };
  const int total = en + fn;
  if (total == 0) return 0;
  double q = next();
  for (int k = 1; k < total; ++k) {
    double qn, err;
    two_sum(q, next(), qn, err);
    if (err != 0) h[n++] = err;
    q = qn;
  }
  if (q != 0) h[n++] = q;
  return n;
}

// h = e * b (Shewchuk's scale_expansion_zeroelim, Two_Sum in place of Fast_Two_Sum); at most
// 2 en components.
int scale(const double* e, int en, double b, double* h) {
  if (en == 0 || b == 0) return 0;
  int n = 0;
  double q, err;
  two_product(e[0], b, q, err);
  if (err != 0) h[n++] = err;
  for (int i = 1; i < en; ++i) {
    double p1, p0, s;
    two_product(e[i], b, p1, p0);
    two_sum(q, p0, s, err);
    if (err != 0) h[n++] = err;
    two_sum(p1, s, q, err);
    if (err != 0) h[n++] = err;
  }
  if (q != 0) h[n++] = q;
  return n;
}

// h = e * f for f of at most two components; at most 4 en components (kMax: en's bound).
template <int kMax>
int product(const double* e, int en, const double* f, int fn, double* h) {
  if (fn == 0) return 0;
  if (fn == 1) return scale(e, en, f[0], h);
  double a[2 * kMax], b[2 * kMax];
  const int an = scale(e, en, f[0], a);
  const int bn = scale(e, en, f[1], b);
  return sum(a, an, b, bn, h);
}

void negate(double* e, int n) {
  for (int i = 0; i < n; ++i) e[i] = -e[i];
}

// h = u0 * v1 - u1 * v0 for two-component operands: at most 16 components.
int cross(const double* u0, int u0n, const double* u1, int u1n, const double* v0, int v0n,
          const double* v1, int v1n, double* h) {
  double a[8], b[8];
  const int an = product<2>(u0, u0n, v1, v1n, a);
  const int bn = product<2>(u1, u1n, v0, v0n, b);
  negate(b, bn);
  return sum(a, an, b, bn, h);
}

int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  double ux[2], uy[2], vx[2], vy[2], h[16];
  const int uxn = difference(bx, ax, ux), uyn = difference(by, ay, uy);
  const int vxn = difference(cx, ax, vx), vyn = difference(cy, ay, vy);
  return sign(h, cross(ux, uxn, uy, uyn, vx, vxn, vy, vyn, h));
}

int orient3d_exact(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d) {
  double u[3][2], v[3][2], w[3][2];
  int un[3], vn[3], wn[3];
  for (int k = 0; k < 3; ++k) {
    un[k] = difference(b[k], a[k], u[k]);
    vn[k] = difference(c[k], a[k], v[k]);
    wn[k] = difference(d[k], a[k], w[k]);
  }
  // (u x v) . w: each component of u x v at most 16 components, each term at most 64.
  double terms[3][64];
  int tn[3];
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    double n[16];
    const int nn = cross(u[i], un[i], u[j], un[j], v[i], vn[i], v[j], vn[j], n);
    tn[k] = product<16>(n, nn, w[k], wn[k], terms[k]);
  }
  double s01[128], all[192];
  const int n01 = sum(terms[0], tn[0], terms[1], tn[1], s01);
  return sign(all, sum(s01, n01, terms[2], tn[2], all));
}

}  // namespace

int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double left = (bx - ax) * (cy - ay);
  const double right = (by - ay) * (cx - ax);
  const double det = left - right;
  const double bound = kOrient2dBound * (std::abs(left) + std::abs(right));
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return orient2d_exact(ax, ay, bx, by, cx, cy);
}

int orient3d_filtered(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  const double uyvz = uy * vz, uzvy = uz * vy;
  const double uzvx = uz * vx, uxvz = ux * vz;
  const double uxvy = ux * vy, uyvx = uy * vx;
  const double det = (uyvz - uzvy) * wx + (uzvx - uxvz) * wy + (uxvy - uyvx) * wz;
  const double permanent = (std::abs(uyvz) + std::abs(uzvy)) * std::abs(wx) +
                           (std::abs(uzvx) + std::abs(uxvz)) * std::abs(wy) +
                           (std::abs(uxvy) + std::abs(uyvx)) * std::abs(wz);
  const double bound = kOrient3dBound * permanent;
  if (det > bound) return 1;
  if (-det > bound) return -1;
  return kUnsettled;
}

int orient3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d) {
  const int s = orient3d_filtered(a, b, c, d);
  if (s != kUnsettled) return s;
  // Four points with one coordinate equal lie in an axis-aligned plane: exactly 0 (the flat
  // faces of CAD parts, the polar ring of a lat-long sphere), without the expansions.
  for (int k = 0; k < 3; ++k)
    if (a[k] == b[k] && a[k] == c[k] && a[k] == d[k]) return 0;
  return orient3d_exact(a, b, c, d);
}

int orient2d_projected(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       int axis) {
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  return orient2d(a[i], a[j], b[i], b[j], c[i], c[j]);
}

}  // namespace remesh::predicates

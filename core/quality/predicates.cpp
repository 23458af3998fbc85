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

/// A fixed-capacity expansion (N components at most).
template <int N>
struct Expansion {
  std::array<double, N> c{};
  int n = 0;

  void push(double v) {
    if (v != 0) c[n++] = v;
  }
  int sign() const { return n == 0 ? 0 : (c[n - 1] > 0 ? 1 : -1); }
};

// The exact difference a - b as an expansion of at most two components.
Expansion<2> difference(double a, double b) {
  double x, y;
  two_diff(a, b, x, y);
  Expansion<2> e;
  e.push(y);
  e.push(x);
  return e;
}

// e + f (Shewchuk's fast expansion sum with zero elimination, Two_Sum throughout): merge the
// components by magnitude, then carry a running sum through the merged sequence.
template <int N, int M>
Expansion<N + M> sum(const Expansion<N>& e, const Expansion<M>& f) {
  Expansion<N + M> h;
  int i = 0, j = 0;
  auto next = [&]() {
    if (j >= f.n || (i < e.n && std::abs(e.c[i]) < std::abs(f.c[j]))) return e.c[i++];
    return f.c[j++];
  };
  const int total = e.n + f.n;
  if (total == 0) return h;
  double q = next();
  for (int k = 1; k < total; ++k) {
    double qn, err;
    two_sum(q, next(), qn, err);
    h.push(err);
    q = qn;
  }
  h.push(q);
  return h;
}

// e * b (Shewchuk's scale_expansion_zeroelim, Two_Sum in place of Fast_Two_Sum).
template <int N>
Expansion<2 * N> scale(const Expansion<N>& e, double b) {
  Expansion<2 * N> h;
  if (e.n == 0 || b == 0) return h;
  double q, err;
  two_product(e.c[0], b, q, err);
  h.push(err);
  for (int i = 1; i < e.n; ++i) {
    double p1, p0, s;
    two_product(e.c[i], b, p1, p0);
    two_sum(q, p0, s, err);
    h.push(err);
    two_sum(p1, s, q, err);
    h.push(err);
  }
  h.push(q);
  return h;
}

template <int N>
Expansion<N> negated(Expansion<N> e) {
  for (int i = 0; i < e.n; ++i) e.c[i] = -e.c[i];
  return e;
}

// e * f for a two-component f: the sum of e scaled by each component.
template <int N>
Expansion<4 * N> product(const Expansion<N>& e, const Expansion<2>& f) {
  Expansion<4 * N> h;
  if (f.n == 0) return h;
  const auto first = scale(e, f.c[0]);
  if (f.n == 1) {
    h.n = first.n;
    for (int i = 0; i < first.n; ++i) h.c[i] = first.c[i];
    return h;
  }
  return sum(first, scale(e, f.c[1]));
}

// Exact sign of ux*vy - uy*vx for two-component expansions.
int cross2_sign(const Expansion<2>& ux, const Expansion<2>& uy, const Expansion<2>& vx,
                const Expansion<2>& vy) {
  return sum(product(ux, vy), negated(product(uy, vx))).sign();
}

int orient2d_exact(double ax, double ay, double bx, double by, double cx, double cy) {
  return cross2_sign(difference(bx, ax), difference(by, ay), difference(cx, ax),
                     difference(cy, ay));
}

int orient3d_exact(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                   const Eigen::Vector3d& d) {
  std::array<Expansion<2>, 3> u, v, w;
  for (int k = 0; k < 3; ++k) {
    u[k] = difference(b[k], a[k]);
    v[k] = difference(c[k], a[k]);
    w[k] = difference(d[k], a[k]);
  }
  // (u x v) . w, each component of u x v an expansion of at most 16 components.
  auto cross = [&](int i, int j) { return sum(product(u[i], v[j]), negated(product(u[j], v[i]))); };
  const auto nx = cross(1, 2), ny = cross(2, 0), nz = cross(0, 1);
  return sum(sum(product(nx, w[0]), product(ny, w[1])), product(nz, w[2])).sign();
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

int orient3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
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
  return orient3d_exact(a, b, c, d);
}

int orient2d_projected(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       int axis) {
  const int i = (axis + 1) % 3, j = (axis + 2) % 3;
  return orient2d(a[i], a[j], b[i], b[j], c[i], c[j]);
}

}  // namespace remesh::predicates

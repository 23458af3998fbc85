#pragma once
/// @file hyper_dual.h
/// Forward-mode hyper-dual numbers a + b e1 + c e2 + d e1e2 (e1^2 = e2^2 = 0, e1e2 != 0):
/// seeding x_i with e1 and x_j with e2 gives f, df/dx_i, df/dx_j and d2f/dx_i dx_j exactly
/// (to rounding) in one evaluation (Fike & Alonso 2011). Used for the gradients and Hessians of
/// the analytic reference surfaces (docs/ALGORITHMS.md §10).

#include <Eigen/Core>
#include <array>
#include <cmath>

namespace remesh::shapes {

struct HyperDual {
  double a = 0.0;  ///< value
  double b = 0.0;  ///< e1 part (first derivative in the e1 direction)
  double c = 0.0;  ///< e2 part (first derivative in the e2 direction)
  double d = 0.0;  ///< e1e2 part (mixed second derivative)

  constexpr HyperDual() = default;
  constexpr HyperDual(double value) : a(value) {}  // NOLINT(google-explicit-constructor)
  constexpr HyperDual(double a_, double b_, double c_, double d_) : a(a_), b(b_), c(c_), d(d_) {}

  /// Applies a scalar function with value f0, first derivative f1 and second derivative f2 at a.
  constexpr HyperDual chain(double f0, double f1, double f2) const {
    return {f0, f1 * b, f1 * c, f1 * d + f2 * b * c};
  }

  constexpr HyperDual& operator+=(const HyperDual& o) {
    a += o.a, b += o.b, c += o.c, d += o.d;
    return *this;
  }
  constexpr HyperDual& operator-=(const HyperDual& o) {
    a -= o.a, b -= o.b, c -= o.c, d -= o.d;
    return *this;
  }
  constexpr HyperDual& operator*=(const HyperDual& o) {
    *this = HyperDual{a * o.a, a * o.b + b * o.a, a * o.c + c * o.a,
                      a * o.d + b * o.c + c * o.b + d * o.a};
    return *this;
  }
  constexpr HyperDual& operator/=(const HyperDual& o) {
    const double inv = 1.0 / o.a;
    return *this *= o.chain(inv, -inv * inv, 2.0 * inv * inv * inv);
  }
};

constexpr HyperDual operator-(const HyperDual& x) { return {-x.a, -x.b, -x.c, -x.d}; }
constexpr HyperDual operator+(HyperDual x, const HyperDual& y) { return x += y; }
constexpr HyperDual operator-(HyperDual x, const HyperDual& y) { return x -= y; }
constexpr HyperDual operator*(HyperDual x, const HyperDual& y) { return x *= y; }
constexpr HyperDual operator/(HyperDual x, const HyperDual& y) { return x /= y; }

inline HyperDual sqrt(const HyperDual& x) {
  const double s = std::sqrt(x.a);
  return x.chain(s, 0.5 / s, -0.25 / (s * x.a));
}
inline HyperDual sin(const HyperDual& x) {
  return x.chain(std::sin(x.a), std::cos(x.a), -std::sin(x.a));
}
inline HyperDual cos(const HyperDual& x) {
  return x.chain(std::cos(x.a), -std::sin(x.a), -std::cos(x.a));
}

/// Value, gradient and Hessian of f : R^3 -> R, where f is callable with a
/// std::array<HyperDual, 3> and returns a HyperDual (6 evaluations, one per i <= j).
struct Derivatives3 {
  double value = 0.0;
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  Eigen::Matrix3d hessian = Eigen::Matrix3d::Zero();
};

template <class F>
Derivatives3 derivatives3(const F& f, const Eigen::Vector3d& x) {
  Derivatives3 out;
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      std::array<HyperDual, 3> xs{HyperDual(x[0]), HyperDual(x[1]), HyperDual(x[2])};
      xs[i].b = 1.0;
      xs[j].c = 1.0;
      const HyperDual r = f(xs);
      out.value = r.a;
      if (i == j) out.gradient[i] = r.b;
      out.hessian(i, j) = out.hessian(j, i) = r.d;
    }
  }
  return out;
}

/// Gradient only (3 evaluations with e1 seeds).
template <class F>
Eigen::Vector3d gradient3(const F& f, const Eigen::Vector3d& x) {
  Eigen::Vector3d g;
  for (int i = 0; i < 3; ++i) {
    std::array<HyperDual, 3> xs{HyperDual(x[0]), HyperDual(x[1]), HyperDual(x[2])};
    xs[i].b = 1.0;
    g[i] = f(xs).b;
  }
  return g;
}

}  // namespace remesh::shapes

#include "core/shapes/reference_surfaces.h"

#include <array>
#include <cmath>
#include <string>

#include "core/shapes/hyper_dual.h"
#include "core/util/errors.h"
#include "core/util/format.h"

namespace remesh::shapes {
namespace {

using std::sqrt;  // sqrt(HyperDual) is found by ADL, sqrt(double) here

// F of each surface, once, as a template over the scalar type.
template <class S>
S sphere_f(const std::array<S, 3>& x, double r) {
  return sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]) - r;
}
template <class S>
S torus_f(const std::array<S, 3>& x, double big_r, double r) {
  const S q = sqrt(x[0] * x[0] + x[1] * x[1]) - big_r;
  return q * q + x[2] * x[2] - r * r;
}
template <class S>
S ellipsoid_f(const std::array<S, 3>& x, double a, double b, double c) {
  return x[0] * x[0] / (a * a) + x[1] * x[1] / (b * b) + x[2] * x[2] / (c * c) - 1.0;
}
template <class S>
S harmonic_f(const std::array<S, 3>& x, double eps) {
  const S n = sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
  const S q = (x[0] * x[0] - x[1] * x[1]) * x[2];
  return n - 1.0 - eps * q / (n * n * n);
}
template <class S>
std::array<S, 3> harmonic_x(const S& t, const S& p, double eps) {
  using std::cos;
  using std::sin;
  const S st = sin(t), ct = cos(t);
  const S r = 1.0 + eps * st * st * ct * cos(2.0 * p);
  return {r * st * cos(p), r * st * sin(p), r * ct};
}

std::array<double, 3> arr(const Vec3& x) { return {x[0], x[1], x[2]}; }

Vec3 direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

void require_positive(const char* shape, const char* name, double v) {
  if (!std::isfinite(v) || v <= 0.0)
    throw InvalidInput(std::string(shape) + ": " + name +
                       " must be a finite positive radius (got " + shortest_decimal(v) + ")");
}

}  // namespace

// ---- Sphere --------------------------------------------------------------------------------

Sphere::Sphere(double r) : r_(r) { require_positive("sphere", "r", r); }
double Sphere::value(const Vec3& x) const { return sphere_f(arr(x), r_); }
Vec3 Sphere::gradient(const Vec3& x) const {
  return gradient3([this](const auto& y) { return sphere_f(y, r_); }, x);
}
Eigen::Matrix3d Sphere::hessian(const Vec3& x) const {
  return derivatives3([this](const auto& y) { return sphere_f(y, r_); }, x).hessian;
}
Vec3 Sphere::closest_point(const Vec3& p) const {
  const double n = p.norm();
  if (n == 0.0) return {r_, 0.0, 0.0};  // every point is closest; pick one
  return (r_ / n) * p;
}
Eigen::AlignedBox3d Sphere::bounding_box() const {
  return {Vec3::Constant(-r_), Vec3::Constant(r_)};
}
std::string Sphere::spec() const { return "sphere:r=" + shortest_decimal(r_); }
std::optional<Vec3> Sphere::radial_point(double theta, double phi) const {
  return r_ * direction(theta, phi);
}

// ---- Torus ---------------------------------------------------------------------------------

Torus::Torus(double major_radius, double minor_radius) : big_r_(major_radius), r_(minor_radius) {
  require_positive("torus", "R", big_r_);
  require_positive("torus", "r", r_);
  if (r_ >= big_r_)
    throw InvalidInput("torus: the tube radius r must be smaller than R (got R=" + shortest_decimal(big_r_) +
                       ", r=" + shortest_decimal(r_) + ")");
}
double Torus::value(const Vec3& x) const { return torus_f(arr(x), big_r_, r_); }
Vec3 Torus::gradient(const Vec3& x) const {
  return gradient3([this](const auto& y) { return torus_f(y, big_r_, r_); }, x);
}
Eigen::Matrix3d Torus::hessian(const Vec3& x) const {
  return derivatives3([this](const auto& y) { return torus_f(y, big_r_, r_); }, x).hessian;
}
Vec3 Torus::closest_point(const Vec3& p) const {
  const double rho = std::hypot(p[0], p[1]);
  const Vec3 c = rho > 0.0 ? Vec3(big_r_ * p[0] / rho, big_r_ * p[1] / rho, 0.0)
                           : Vec3(big_r_, 0.0, 0.0);  // on the axis: every core point is closest
  const Vec3 d = p - c;
  const double n = d.norm();
  if (n == 0.0) return c + Vec3(0.0, 0.0, r_);  // on the core circle: pick one
  return c + (r_ / n) * d;
}
Eigen::AlignedBox3d Torus::bounding_box() const {
  const double e = big_r_ + r_;
  return {Vec3(-e, -e, -r_), Vec3(e, e, r_)};
}
std::string Torus::spec() const { return "torus:R=" + shortest_decimal(big_r_) + ",r=" + shortest_decimal(r_); }

// ---- Ellipsoid -----------------------------------------------------------------------------

Ellipsoid::Ellipsoid(double a, double b, double c) : a_(a), b_(b), c_(c) {
  require_positive("ellipsoid", "a", a);
  require_positive("ellipsoid", "b", b);
  require_positive("ellipsoid", "c", c);
}
double Ellipsoid::value(const Vec3& x) const { return ellipsoid_f(arr(x), a_, b_, c_); }
Vec3 Ellipsoid::gradient(const Vec3& x) const {
  return gradient3([this](const auto& y) { return ellipsoid_f(y, a_, b_, c_); }, x);
}
Eigen::Matrix3d Ellipsoid::hessian(const Vec3& x) const {
  return derivatives3([this](const auto& y) { return ellipsoid_f(y, a_, b_, c_); }, x).hessian;
}
Eigen::AlignedBox3d Ellipsoid::bounding_box() const {
  return {Vec3(-a_, -b_, -c_), Vec3(a_, b_, c_)};
}
std::string Ellipsoid::spec() const {
  return "ellipsoid:a=" + shortest_decimal(a_) + ",b=" + shortest_decimal(b_) + ",c=" + shortest_decimal(c_);
}
std::optional<Vec3> Ellipsoid::radial_point(double theta, double phi) const {
  const Vec3 d = direction(theta, phi);
  const double s = d[0] * d[0] / (a_ * a_) + d[1] * d[1] / (b_ * b_) + d[2] * d[2] / (c_ * c_);
  return d / std::sqrt(s);
}

// ---- Harmonic ------------------------------------------------------------------------------

HarmonicSurface::HarmonicSurface(double eps) : eps_(eps) {
  if (!std::isfinite(eps) || std::abs(eps) >= 2.5)
    throw InvalidInput("harmonic: eps must be finite with |eps| < 2.5 (got " + shortest_decimal(eps) + ")");
}
double HarmonicSurface::value(const Vec3& x) const { return harmonic_f(arr(x), eps_); }
Vec3 HarmonicSurface::gradient(const Vec3& x) const {
  return gradient3([this](const auto& y) { return harmonic_f(y, eps_); }, x);
}
Eigen::Matrix3d HarmonicSurface::hessian(const Vec3& x) const {
  return derivatives3([this](const auto& y) { return harmonic_f(y, eps_); }, x).hessian;
}
Eigen::AlignedBox3d HarmonicSurface::bounding_box() const {
  // max |Y| = 2/(3 sqrt 3) < 0.385.
  const double e = 1.0 + 0.385 * std::abs(eps_);
  return {Vec3::Constant(-e), Vec3::Constant(e)};
}
std::string HarmonicSurface::spec() const { return "harmonic:eps=" + shortest_decimal(eps_); }
std::optional<Vec3> HarmonicSurface::radial_point(double theta, double phi) const {
  return parametrization(theta, phi);
}
Vec3 HarmonicSurface::parametrization(double theta, double phi) const {
  const auto x = harmonic_x(theta, phi, eps_);
  return {x[0], x[1], x[2]};
}
HarmonicSurface::Patch HarmonicSurface::patch(double theta, double phi) const {
  // Seeds: (e1, e2) on (t, t), (t, p), (p, p).
  const auto eval = [&](bool t1, bool t2) {
    const HyperDual t(theta, t1 ? 1.0 : 0.0, t2 ? 1.0 : 0.0, 0.0);
    const HyperDual p(phi, t1 ? 0.0 : 1.0, t2 ? 0.0 : 1.0, 0.0);
    return harmonic_x(t, p, eps_);
  };
  const auto tt = eval(true, true), tp = eval(true, false), pp = eval(false, false);
  Patch out;
  for (int i = 0; i < 3; ++i) {
    out.x[i] = tt[i].a;
    out.x_t[i] = tt[i].b;
    out.x_p[i] = pp[i].b;
    out.x_tt[i] = tt[i].d;
    out.x_tp[i] = tp[i].d;
    out.x_pp[i] = pp[i].d;
  }
  return out;
}

}  // namespace remesh::shapes

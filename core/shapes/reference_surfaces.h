#pragma once
/// @file reference_surfaces.h
/// The concrete analytic reference surfaces of docs/ALGORITHMS.md §10 (usually made through
/// parse_reference). F is written once as a template over the scalar type; gradients and
/// Hessians come from hyper-dual numbers (core/shapes/hyper_dual.h).

#include "core/shapes/implicit_surface.h"

namespace remesh::shapes {

/// Sphere |x| = r: F = |x| - r. Closed-form closest point r p/|p|.
class Sphere final : public ImplicitSurface {
 public:
  /// @throws InvalidInput if r is not finite and positive.
  explicit Sphere(double r = 1.0);
  double radius() const { return r_; }
  double value(const Vec3& x) const override;
  Vec3 gradient(const Vec3& x) const override;
  Eigen::Matrix3d hessian(const Vec3& x) const override;
  Vec3 closest_point(const Vec3& p) const override;
  Eigen::AlignedBox3d bounding_box() const override;
  std::string spec() const override;
  std::optional<Vec3> radial_point(double theta, double phi) const override;

 private:
  double r_;
};

/// Torus around the z axis: F = (sqrt(x^2+y^2) - R)^2 + z^2 - r^2 (§10.1), closed-form closest
/// point. Not star-shaped (no radial_point).
class Torus final : public ImplicitSurface {
 public:
  /// @throws InvalidInput unless 0 < r < R (finite).
  Torus(double major_radius = 1.0, double minor_radius = 0.3);
  double major_radius() const { return big_r_; }
  double minor_radius() const { return r_; }
  double value(const Vec3& x) const override;
  Vec3 gradient(const Vec3& x) const override;
  Eigen::Matrix3d hessian(const Vec3& x) const override;
  Vec3 closest_point(const Vec3& p) const override;
  Eigen::AlignedBox3d bounding_box() const override;
  std::string spec() const override;

 private:
  double big_r_, r_;
};

/// Ellipsoid F = x^2/a^2 + y^2/b^2 + z^2/c^2 - 1 (§10.2); generic closest point.
class Ellipsoid final : public ImplicitSurface {
 public:
  /// @throws InvalidInput if a semi-axis is not finite and positive.
  Ellipsoid(double a = 1.0, double b = 2.0, double c = 3.0);
  Vec3 semi_axes() const { return {a_, b_, c_}; }
  double value(const Vec3& x) const override;
  Vec3 gradient(const Vec3& x) const override;
  Eigen::Matrix3d hessian(const Vec3& x) const override;
  Eigen::AlignedBox3d bounding_box() const override;
  std::string spec() const override;
  std::optional<Vec3> radial_point(double theta, double phi) const override;

 private:
  double a_, b_, c_;
};

/// Spherical-harmonic surface r(t, p) = 1 + eps Y(t, p), Y = sin^2 t cos t cos 2p (§10.3), as the
/// implicit F(x) = |x| - 1 - eps Q(x)/|x|^3, Q = (x^2 - y^2) z; generic closest point.
class HarmonicSurface final : public ImplicitSurface {
 public:
  /// Parametric derivatives of X(theta, phi) (subscripts: t = theta, p = phi).
  struct Patch {
    Vec3 x, x_t, x_p, x_tt, x_tp, x_pp;
  };
  /// @throws InvalidInput unless |eps| < 2.5 (r > 0 everywhere needs |eps| < 3 sqrt(3)/2).
  explicit HarmonicSurface(double eps = 0.5);
  double eps() const { return eps_; }
  double value(const Vec3& x) const override;
  Vec3 gradient(const Vec3& x) const override;
  Eigen::Matrix3d hessian(const Vec3& x) const override;
  Eigen::AlignedBox3d bounding_box() const override;
  std::string spec() const override;
  /// X(theta, phi) = r(theta, phi) (sin t cos p, sin t sin p, cos t).
  std::optional<Vec3> radial_point(double theta, double phi) const override;
  Vec3 parametrization(double theta, double phi) const;
  /// X and its first and second derivatives (exact, by hyper-dual numbers).
  Patch patch(double theta, double phi) const;

 private:
  double eps_;
};

}  // namespace remesh::shapes

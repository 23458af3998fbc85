#pragma once
/// @file implicit_surface.h
/// Analytic reference surfaces F(x) = 0 (F < 0 inside, outward normal = grad F/|grad F|) with
/// exact closest point, normal and curvatures (ALGORITHMS.md §10).
/// Sign convention (project-wide): curvatures are measured with the outward normal, so convex
/// regions have NEGATIVE mean curvature (H = -1/r on a sphere of radius r); K = 1/r^2.
/// H is the average of the principal curvatures.

#include <memory>
#include <string>
#include <string_view>

#include "core/mesh/tri_mesh.h"

namespace remesh::shapes {

class ImplicitSurface {
 public:
  virtual ~ImplicitSurface() = default;
  virtual double value(const Vec3& x) const = 0;           ///< F(x)
  virtual Vec3 gradient(const Vec3& x) const = 0;          ///< grad F(x)
  virtual Eigen::Matrix3d hessian(const Vec3& x) const = 0;  ///< Hessian of F at x
  /// Closest point on F = 0 (|F| <= 1e-12 relative at the result).
  virtual Vec3 closest_point(const Vec3& p) const;
  /// Outward unit normal at the closest point of p.
  Vec3 normal(const Vec3& p) const;
  /// Mean (average) and Gaussian curvature at the closest point of p (Goldman's formulas).
  double mean_curvature(const Vec3& p) const;
  double gauss_curvature(const Vec3& p) const;
  /// Axis-aligned box that contains the surface.
  virtual Eigen::AlignedBox3d bounding_box() const = 0;
  /// The spec string that parses back to this surface, e.g. "torus:R=1,r=0.3".
  virtual std::string spec() const = 0;
};

/// Parses "sphere:r=1", "torus:R=1,r=0.3", "ellipsoid:a=1,b=2,c=3", "harmonic:eps=0.5"
/// (parameters optional, defaults as shown). @throws InvalidInput naming the bad part.
std::unique_ptr<ImplicitSurface> parse_reference(std::string_view spec);

}  // namespace remesh::shapes

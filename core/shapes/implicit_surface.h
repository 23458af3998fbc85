#pragma once
/// @file implicit_surface.h
/// Analytic reference surfaces F(x) = 0 (F < 0 inside, outward normal = grad F/|grad F|) with
/// exact closest point, normal and curvatures (docs/ALGORITHMS.md §10).
/// Sign convention (project-wide): curvatures are measured with the outward normal, so convex
/// regions have NEGATIVE mean curvature (H = -1/r on a sphere of radius r); K = 1/r^2.
/// H is the average of the principal curvatures.

#include <memory>
#include <optional>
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
  /// For surfaces star-shaped with respect to the origin: the point where the ray from the
  /// origin in direction (sin t cos p, sin t sin p, cos t) meets the surface (used by
  /// latlong_mesh). std::nullopt (the default) for surfaces that are not star-shaped.
  virtual std::optional<Vec3> radial_point(double theta, double phi) const;
  /// For surfaces with creases: the distance from p to the nearest exact crease curve;
  /// std::nullopt (the default) for smooth surfaces.
  virtual std::optional<double> feature_distance(const Vec3& p) const;
};

/// Goldman's mean curvature (average of the principal curvatures, outward normal grad F/|grad F|,
/// H = -1/r on a sphere) of the level set through a point with gradient g and Hessian h.
double goldman_mean_curvature(const Vec3& g, const Eigen::Matrix3d& h);
/// Goldman's Gaussian curvature g^T adj(h) g / |g|^4.
double goldman_gauss_curvature(const Vec3& g, const Eigen::Matrix3d& h);

/// The generic closest point of docs/ALGORITHMS.md §10: 3 gradient steps q <- q - F grad F/|grad F|^2,
/// then Newton on the Lagrange system q - p + lambda grad F(q) = 0, F(q) = 0 until |dq| < 1e-14
/// (at most 20 steps). @throws SolverError if the iteration produces a non-finite point.
Vec3 generic_closest_point(const ImplicitSurface& surface, const Vec3& p);

/// Parses "sphere:r=1", "torus:R=1,r=0.3", "ellipsoid:a=1,b=2,c=3", "harmonic:eps=0.5",
/// "cylinder:r=1,L=1" (the flat-capped cylinder of feature_shapes.h)
/// (parameters optional, defaults as shown). @throws InvalidInput naming the bad part.
std::unique_ptr<ImplicitSurface> parse_reference(std::string_view spec);

}  // namespace remesh::shapes

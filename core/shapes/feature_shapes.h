#pragma once
/// @file feature_shapes.h
/// Analytic shapes with exact creases [ours], for convergence studies of the feature model
/// (core/features): a flat-capped cylinder and its irregular meshes.

#include <cstdint>

#include "core/mesh/tri_mesh.h"
#include "core/shapes/implicit_surface.h"

namespace remesh::shapes {

/// The closed cylinder rho <= r, |z| <= L: F = max(rho - r, |z| - L), two circular creases
/// (rho = r, z = +-L) with a 90 degree dihedral angle. Exact closest point (the nearer of the
/// side's and the caps' closest points) and exact distance to the creases.
class CappedCylinder final : public ImplicitSurface {
 public:
  /// @throws InvalidInput unless r and L are finite and positive.
  explicit CappedCylinder(double r = 1.0, double half_length = 1.0);
  double radius() const { return r_; }
  double half_length() const { return l_; }
  double value(const Vec3& x) const override;
  Vec3 gradient(const Vec3& x) const override;
  Eigen::Matrix3d hessian(const Vec3& x) const override;
  Vec3 closest_point(const Vec3& p) const override;
  Eigen::AlignedBox3d bounding_box() const override;
  std::string spec() const override;
  std::optional<double> feature_distance(const Vec3& p) const override;

 private:
  double r_, l_;
};

/// An irregular mesh of the capped cylinder with edges about h: rings on the side and
/// concentric rings on the caps, sharing the two crease rings (so the creases are edges of the
/// mesh), every vertex moved along the surface by up to jitter/2 of its spacing (crease
/// vertices only along the crease; jitter <= 0.6 keeps the rings ordered), vertices exactly on
/// the surface, outward oriented. @throws InvalidInput for h <= 0 or jitter outside [0, 0.6].
TriMesh capped_cylinder_mesh(const CappedCylinder& shape, double h, double jitter, uint32_t seed);

}  // namespace remesh::shapes

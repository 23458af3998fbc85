#pragma once
/// @file predicates.h
/// Exact orientation predicates on double coordinates: the sign of the 2D and 3D orientation
/// determinants, first evaluated in double precision and accepted when its magnitude exceeds
/// an error bound computed from the operands (the stage-A filter of J. R. Shewchuk, "Adaptive
/// Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates", Discrete &
/// Computational Geometry 18(3):305-363, 1997), otherwise evaluated exactly with that paper's
/// floating-point expansion arithmetic (two_sum, two_product, expansion sums and scalings).
///
/// The sign is exact for every coordinate that is 0 or of magnitude in [2^-248, 2^300]: every
/// intermediate value then stays a multiple of 2^-900 below 2^910, so no product underflows or
/// overflows (mesh coordinates are far inside this range). Inputs must be finite.

#include <Eigen/Core>

namespace remesh::predicates {

/// Sign of the 2D orientation of (a, b, c): det [b - a, c - a] = (bx-ax)(cy-ay) - (by-ay)(cx-ax).
/// +1 when a, b, c turn counterclockwise, -1 clockwise, 0 when collinear (or coincident).
int orient2d(double ax, double ay, double bx, double by, double cx, double cy);

/// Sign of the 3D orientation of (a, b, c, d): ((b - a) x (c - a)) . (d - a). +1 when d lies on
/// the side of the plane through a, b, c that the normal (b - a) x (c - a) points to (a, b, c
/// counterclockwise seen from d), -1 on the other side, 0 when the four points are coplanar
/// (always when a, b, c are collinear). This is minus Shewchuk's orient3d.
int orient3d(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
             const Eigen::Vector3d& d);

/// What orient3d_filtered returns when the double evaluation does not settle the sign.
inline constexpr int kUnsettled = 2;

/// orient3d's sign when its double evaluation settles it (the filter above), else kUnsettled:
/// for callers that have a cheaper way to their answer than the exact sign. Never wrong.
int orient3d_filtered(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                      const Eigen::Vector3d& d);

/// orient2d of the projections of a, b, c that drop coordinate `axis` (0, 1 or 2), keeping the
/// coordinates (axis+1)%3 and (axis+2)%3 in that order: the sign of component `axis` of
/// (b - a) x (c - a). All three are 0 exactly when a, b, c are collinear.
int orient2d_projected(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                       int axis);

}  // namespace remesh::predicates

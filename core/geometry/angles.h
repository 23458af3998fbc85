#pragma once
/// @file angles.h
/// Angles between vectors and at the corners of a triangle, in radians, by the atan2 form
/// (accurate near 0 and pi, where acos of a normalized dot product loses half the digits).
/// The quality measures, edge flips and the feature model all measure angles this way.

#include <array>
#include <cmath>

#include "core/mesh/tri_mesh.h"

namespace remesh::geometry {

/// Angle between u and w: atan2(|u x w|, u . w), in [0, pi]; 0 when either is zero.
inline double angle_between(const Vec3& u, const Vec3& w) {
  return std::atan2(u.cross(w).norm(), u.dot(w));
}

/// Interior angle at `apex` of the triangle (apex, p, q): the angle between p - apex and
/// q - apex (0 when the corner is degenerate).
inline double corner_angle(const Vec3& apex, const Vec3& p, const Vec3& q) {
  return angle_between(p - apex, q - apex);
}

/// Interior angles of the triangle (a, b, c) at a, b and c.
inline std::array<double, 3> triangle_angles(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {corner_angle(a, b, c), corner_angle(b, c, a), corner_angle(c, a, b)};
}

}  // namespace remesh::geometry

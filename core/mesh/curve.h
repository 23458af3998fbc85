#pragma once
/// @file curve.h
/// Small curve helpers of the feature model (core/features) and adaptation: the turning angle
/// of a polyline and Lagrange interpolation of points given at parameters (the feature curves'
/// local polynomials).

#include <cmath>
#include <span>
#include <utility>

#include "core/mesh/tri_mesh.h"

namespace remesh {

/// Angle between the segments prev -> p and p -> next (0 = straight), radians.
inline double turning_angle(const Vec3& prev, const Vec3& p, const Vec3& next) {
  const Vec3 in = p - prev, out = next - p;
  return std::atan2(in.cross(out).norm(), in.dot(out));
}

/// The Lagrange interpolant through the (parameter, point) pairs, evaluated at s.
inline Vec3 lagrange_point(std::span<const std::pair<double, Vec3>> nodes, double s) {
  Vec3 x = Vec3::Zero();
  for (size_t i = 0; i < nodes.size(); ++i) {
    double w = 1;
    for (size_t j = 0; j < nodes.size(); ++j)
      if (j != i) w *= (s - nodes[j].first) / (nodes[i].first - nodes[j].first);
    x += w * nodes[i].second;
  }
  return x;
}

}  // namespace remesh

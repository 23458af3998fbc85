#pragma once
/// @file curve.h
/// Small curve helpers shared by the boundary handling of adapt and optimize: the turning
/// angle of a polyline, of a mesh boundary at a vertex, and Lagrange interpolation of points
/// given at parameters (the boundary curves' local cubics).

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

/// Turning angle of the boundary at boundary vertex v (0 for an interior vertex), radians.
inline double boundary_turn(const TriMesh& mesh, VertexHandle v) {
  for (HalfedgeHandle h : mesh.voh_range(v))
    if (mesh.is_boundary(h))
      return turning_angle(mesh.point(mesh.from_vertex_handle(mesh.prev_halfedge_handle(h))),
                           mesh.point(v), mesh.point(mesh.to_vertex_handle(h)));
  return 0;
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

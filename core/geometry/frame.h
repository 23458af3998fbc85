#pragma once
/// @file frame.h
/// The local uvw frame of a vertex (docs/ALGORITHMS.md §1.2): two tangents and the normal,
/// used by the WLS fits (core/fitting) to put neighbours in local height-function coordinates.

#include <cmath>

#include "core/mesh/tri_mesh.h"

namespace remesh::geometry {

/// An orthonormal, right-handed frame: tangents t1, t2 and normal w (t2 = w x t1).
struct Frame {
  Vec3 t1, t2, w;
};

/// The frame of a unit normal w by the rule of §1.2: t1 is the helper axis e = (0, 1, 0)
/// when |w.x| is the strictly largest component, else e = (1, 0, 0), made orthogonal to w
/// and normalized; t2 = w x t1.
/// @pre |w| = 1.
inline Frame tangent_frame(const Vec3& w) {
  Frame fr;
  fr.w = w;
  const Vec3 e = (std::abs(w.x()) > std::abs(w.y()) && std::abs(w.x()) > std::abs(w.z()))
                     ? Vec3(0, 1, 0)
                     : Vec3(1, 0, 0);
  fr.t1 = (e - e.dot(w) * w).normalized();
  fr.t2 = w.cross(fr.t1);
  return fr;
}

}  // namespace remesh::geometry

#pragma once
/// @file guards.h
/// Checks shared by the adapt module's guarded operations (splits, contractions, cover moves).

#include "core/mesh/tri_mesh.h"

namespace remesh::adapt::detail {

/// Normals of a new triangle and of the one it replaces within 60 deg of each other: a local
/// operation must not turn a triangle over (nor nearly), wherever the neighbourhood's normals
/// point (at a crease or a sharp tip they point every way). True (refused) when either is
/// degenerate.
inline bool turns_over(const Vec3& n_new, const Vec3& n_old) {
  constexpr double kGuardCos = 0.5;  // 60 deg
  const double l = n_new.norm() * n_old.norm();
  return !(l > 0) || n_new.dot(n_old) < kGuardCos * l;
}

}  // namespace remesh::adapt::detail

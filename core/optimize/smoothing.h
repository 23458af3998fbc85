#pragma once
/// @file smoothing.h
/// The weighted Laplacian smoothing sweep of untangling (docs/ALGORITHMS.md §7.2), also the
/// optimizer's step when the minimum angle is below 5 degrees (§4.8); here, below untangle in
/// the layers, so that optimize does not include untangle.

#include <cstdint>
#include <vector>

#include "core/fitting/reconstruction.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::optimize {

/// §7.2 displacement of v: sum_t w_t (c_t - x_v) / sum_t w_t over the incident triangles'
/// centroids c_t, w_t = |c_t - x_v| (not yet made tangential).
Vec3 laplacian_displacement(const TriMesh& mesh, VertexHandle v);

struct SmoothingResult {
  int64_t moved = 0;
  double max_displacement = 0;
};

/// One Jacobi sweep of §7.2: every free vertex (not boundary/locked) moves by its tangential
/// displacement (normal component removed with surface->normal; null: area-weighted
/// normals), full step, then surface->project (null: none); `surface`'s domain is `mesh`. No
/// alpha rule (its barrier would block unfolding). With `guard_folds` (used when the optimizer
/// smooths an unfolded mesh, §4.8) vertices of triangles whose normal would turn by more than
/// 90 degrees are put back [ours].
SmoothingResult smoothing_step(TriMesh& mesh, const fitting::Reconstruction* surface,
                               int threads = 0, const std::vector<char>* locked = nullptr,
                               bool guard_folds = false);

}  // namespace remesh::optimize

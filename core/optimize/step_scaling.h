#pragma once
/// @file step_scaling.h
/// The relaxation factors alpha_v of docs/ALGORITHMS.md §4.6 steps 1-2: the length cap and the
/// prism fold test with asynchronous rescaling (R:S3 check_prism / async_scale_disps).

#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::optimize {

/// Fold parameter of one triangle (x1, x2, x3) moved by (u1, u2, u3): the smallest root
/// s >= -1e-4 (clamped to >= 0) of (c0.c2) s^2 + (c0.c1) s + c0.c0 = 0, where
/// c0 + s c1 + s^2 c2 is the normal after moving by s u. +inf when there is no such root
/// (or the old triangle is degenerate).
double prism_fold_parameter(const Vec3& x1, const Vec3& x2, const Vec3& x3, const Vec3& u1,
                            const Vec3& u2, const Vec3& u3);

struct ScalingOptions {
  double length_cap = 0.5;  ///< alpha_v <= length_cap * (shortest incident edge) / |d_v|
  int max_rounds = 10;      ///< fold-test rounds before the whole step is voided
  double safety = 0.5;      ///< alpha_t = safety * s_t for a triangle with s_t < 1 [ours]
  int threads = 0;          ///< 0 = the default, resolve_threads
};

struct ScalingResult {
  int rounds = 0;         ///< fold-test rounds that rescaled something
  bool rescaled = false;  ///< some alpha was reduced by the fold test
  bool voided = false;    ///< not resolved within max_rounds: all alpha set to 0
};

/// Computes alpha (one per vertex, size n_vertices) for displacements d: the length cap,
/// then the prism fold test repeated until every triangle has s_t >= 1.
/// Vertices with a zero displacement get alpha 0.
ScalingResult scale_displacements(const TriMesh& mesh, const std::vector<Vec3>& d,
                                  std::vector<double>& alpha, const ScalingOptions& options = {});

}  // namespace remesh::optimize

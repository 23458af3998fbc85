#pragma once
/// @file variational_step.h
/// One block-Jacobi step of variational mesh optimization (docs/ALGORITHMS.md §4.4-4.7):
/// tangent-plane Newton directions of the isometry energy, relaxation factors (length cap,
/// prism fold test), projection onto the reference surface, post-check with backtracking.

#include <cstdint>
#include <vector>

#include "core/fitting/reconstruction.h"
#include "core/mesh/tri_mesh.h"
#include "core/optimize/step_scaling.h"

namespace remesh::optimize {

/// Tangent-plane Newton direction at v (§4.5): d = T (-(T^T H T)^{-1} T^T g) with the
/// assembled gradient/Hessian of §4.4; zero if the reduced Hessian is not SPD or an
/// incident triangle is degenerate.
Vec3 newton_direction(const TriMesh& mesh, VertexHandle v, const Vec3& normal);

struct StepOptions {
  ScalingOptions scaling;         ///< length cap and fold test (§4.6 steps 1-2)
  int max_backtrack_rounds = 4;   ///< post-check rounds after projection (§4.6 step 4)
  double min_area_ratio = 0.1;    ///< a moved triangle keeps >= this x its old area
  int threads = 0;                ///< 0 = the default, resolve_threads
  const std::vector<char>* locked = nullptr;  ///< extra fixed vertices (by index), optional
};

struct StepResult {
  int64_t moved = 0;            ///< vertices whose position changed
  ScalingResult scaling;        ///< what the fold test did
  int backtrack_rounds = 0;     ///< post-check rounds that found violations
  int64_t backtracked = 0;      ///< alpha halvings done by the post-check
  int64_t reset = 0;            ///< vertices put back at their old position at the end
  double max_displacement = 0;  ///< largest |x_new - x_old|
  double energy_before = 0, energy_after = 0;
};

/// Moves every free vertex (not on the boundary, not locked) by one Jacobi step and writes
/// the new positions into `mesh`. Topology is unchanged.
/// `surface`: the reconstruction of this mesh's current state (its domain: this mesh) for the
/// tangent planes (normal) and the projection of moved points (project); null: area-weighted
/// normals and no projection (pure tangential moves, e.g. on planar test meshes).
/// @pre triangle mesh without deleted elements.
StepResult variational_step(TriMesh& mesh, const fitting::Reconstruction* surface,
                            const StepOptions& options = {});

/// Free vertices: not on a boundary, not isolated, not locked.
std::vector<char> free_vertices(const TriMesh& mesh, const std::vector<char>* locked);

/// Area-weighted unit vertex normals (sum of unnormalized face normals), §1.1 step 1.
std::vector<Vec3> area_weighted_normals(const TriMesh& mesh);

/// Orthonormal tangents (t1, t2) of a unit normal w, by the rule of §1.2.
void tangent_frame(const Vec3& w, Vec3& t1, Vec3& t2);

}  // namespace remesh::optimize

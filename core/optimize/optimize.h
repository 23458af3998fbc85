#pragma once
/// @file optimize.h
/// One outer iteration of the optimization loop (docs/ALGORITHMS.md §0, paper Fig. 3):
/// valence flips, the reconstruction of the mesh as it is now (fitting::Reconstruction: its
/// own WALF by default, or a fixed reference, §2.4), variational step with projection and the
/// acceptance rule of §4.8, energy flips.

#include <cstdint>
#include <vector>

#include "core/features/feature_curves.h"
#include "core/fitting/reconstruction.h"
#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"
#include "core/ops/edge_flip.h"
#include "core/optimize/variational_step.h"

namespace remesh::optimize {

struct OptimizeOptions {
  fitting::FitOptions fit;                       ///< degree etc. of the default WALF
  StepOptions step;                              ///< alpha rule and post-check
  bool valence_flips = true;                     ///< before the step (§5.3)
  bool energy_flips = true;                      ///< after the step (§5.3)
  /// No move or flip may make two faces intersect that did not [ours]: vertices of a new
  /// intersecting pair go back after the step and after the feature slide, and flips check
  /// their new triangles (quality::IntersectionGuard).
  bool guard_intersections = true;
  /// A hint of cost, never of result: the mesh likely has intersecting pairs (the job's input
  /// has), so those before the moves are counted up front on the iteration's hierarchy;
  /// otherwise they are counted only when a move leaves an intersecting pair.
  bool expect_intersections = false;
  double smoothing_below_deg = 5;   ///< min angle below this: §7 smoothing instead (§4.8)
  double strict_accept_deg = 27;    ///< min angle at or above this: accept only improvements
  /// The variational step's moves that make a triangle's smallest angle worse than it was,
  /// where it is under this, are put back [ours]; 0: off (the adapt stage's guarded attempt
  /// sets 20).
  double guard_angles_below_deg = 0;
  int threads = 0;                  ///< 0 = the default, resolve_threads (fits, step, projection)
  ops::FlipPolicy flip_policy;      ///< which edges may flip (boundary never)
  /// Builds the reconstruction of each iteration on the mesh after the valence flips (the
  /// tangent planes and the projection of the step): e.g. fitting::reconstruction_factory, or
  /// fitting::reference_reconstruction for a fixed reference (§2.4). Empty: the WALF of the
  /// mesh with `fit` (and `threads`).
  fitting::ReconstructionFactory reconstruction;
  /// Feature curves the feature vertices slide along (features.h: they never take the
  /// variational step; corners never move). Null: the curves of the mesh as it is at the
  /// start of the iteration (built only when the mesh has feature edges).
  const features::FeatureCurves* curves = nullptr;
};

struct OptimizeIterationResult {
  int64_t valence_flips = 0, energy_flips = 0;
  StepResult step;
  bool smoothed = false;   ///< min angle < smoothing_below_deg: §7 smoothing was used
  bool accepted = true;    ///< false: positions restored (§4.8), the outer loop should stop
  double min_angle_before_deg = 0, min_angle_after_deg = 0;  ///< around the vertex step
  double max_displacement = 0;
  int64_t fallbacks = 0;   ///< projections that needed the locate fallback
  int64_t feature_moves = 0;  ///< feature vertices slid along their curve
};

/// Runs one outer iteration on `mesh` (vertex count unchanged).
/// @pre triangle mesh without deleted elements, no non-manifold vertices.
OptimizeIterationResult optimize_iteration(TriMesh& mesh, const OptimizeOptions& options = {});

}  // namespace remesh::optimize

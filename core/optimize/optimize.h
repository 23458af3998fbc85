#pragma once
/// @file optimize.h
/// One outer iteration of the optimization loop (docs/ALGORITHMS.md §0, paper Fig. 3):
/// valence flips, WALF of the mesh as it is now, variational step with projection and the
/// acceptance rule of §4.8, energy flips.

#include <cstdint>
#include <vector>

#include "core/features/feature_curves.h"
#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"
#include "core/ops/edge_flip.h"
#include "core/optimize/step_surface.h"
#include "core/optimize/variational_step.h"

namespace remesh::optimize {

struct OptimizeOptions {
  fitting::FitOptions fit;                       ///< degree etc. of the per-iteration WALF
  ProjectionKind projection = ProjectionKind::walf;
  StepOptions step;                              ///< alpha rule and post-check
  bool valence_flips = true;                     ///< before the step (§5.3)
  bool energy_flips = true;                      ///< after the step (§5.3)
  /// No move or flip may make two faces intersect that did not [ours]: vertices of a new
  /// intersecting pair go back after the step and after the feature slide, and flips check
  /// their new triangles (quality::IntersectionGuard).
  bool guard_intersections = true;
  double smoothing_below_deg = 5;   ///< min angle below this: §7 smoothing instead (§4.8)
  double strict_accept_deg = 27;    ///< min angle at or above this: accept only improvements
  int threads = 0;                  ///< 0 = hardware threads (fits, step, projection)
  ops::FlipPolicy flip_policy;      ///< which edges may flip (boundary never)
  /// Optional per-iteration reference other than WALF/linear (takes precedence over
  /// `projection`; ignored with fixed_reference).
  StepSurfaceFactory surface_factory;
  /// Optional fixed reference surface (§2.4) used instead of the per-iteration WALF; must be
  /// built on a mesh with the same vertices (no vertex added or removed since), unless
  /// fixed_reference_hints is false.
  const fitting::SurfaceFitter* fixed_reference = nullptr;
  /// false: the mesh's vertices are not the reference's (an adapted mesh); every projection
  /// searches the reference spatially.
  bool fixed_reference_hints = true;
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

/// Projection onto a fixed reference with per-vertex hints (§2.4): each vertex remembers the
/// reference vertex nearest to its last projection and searches from there.
class FixedReference {
 public:
  /// `mesh` is the mesh being moved (its points are read by the normals); its vertex v starts
  /// its search at reference vertex v, vertices beyond the reference's count search spatially.
  /// @pre both outlive this object.
  /// hints = false: no vertex correspondence, every search is spatial.
  FixedReference(const fitting::SurfaceFitter& reference, const TriMesh& mesh, bool hints = true);
  /// StepSurface that projects onto the reference; normals: the reference's fitted normals
  /// at each vertex's location. Thread-safe across distinct vertices.
  StepSurface surface(ProjectionKind kind);

 private:
  /// Parent triangle of p for vertex v: from v's hint, spatially when that fails.
  fitting::Location locate(VertexHandle v, const Vec3& p);
  const fitting::SurfaceFitter* ref_;
  const TriMesh* mesh_;
  std::vector<VertexHandle> hint_;
};

}  // namespace remesh::optimize

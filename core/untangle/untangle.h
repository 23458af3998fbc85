#pragma once
/// @file untangle.h
/// Untangling of mildly folded meshes (docs/ALGORITHMS.md §7, paper §4.2): weighted Laplacian
/// smoothing with projection onto WALF of the old mesh, interleaved with valence flips
/// (before) and angle flips (after), until no fold is left and the minimum angle is > 5 deg.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"
#include "core/ops/edge_flip.h"
#include "core/optimize/smoothing.h"
#include "core/optimize/step_surface.h"

namespace remesh::untangle {

// The smoothing step lives in core/optimize (the optimizer uses it below 5 deg, §4.8).
using optimize::laplacian_displacement;
using optimize::SmoothingResult;
using optimize::smoothing_step;

struct UntangleOptions {
  fitting::FitOptions fit;  ///< WALF built on the mesh at the start of each iteration
  optimize::ProjectionKind projection = optimize::ProjectionKind::walf;
  int max_iterations = 50;       ///< §7.3 cap [ours]
  double min_angle_deg = 5;      ///< done when no fold and min angle above this
  int threads = 0;               ///< 0 = hardware threads
  ops::FlipPolicy flip_policy;   ///< which edges may flip (boundary never)
  const std::vector<char>* locked = nullptr;  ///< extra fixed vertices, optional
  /// Optional per-iteration reference other than WALF/linear (takes precedence).
  optimize::StepSurfaceFactory surface_factory;
  /// Optional fixed reference (§2.4, as optimize::OptimizeOptions::fixed_reference): for a
  /// fold-free mesh whose small angles alone call for smoothing; `projection` still applies.
  const fitting::SurfaceFitter* fixed_reference = nullptr;
};

struct UntangleIterationResult {
  int64_t valence_flips = 0, angle_flips = 0;
  SmoothingResult smoothing;
  int64_t folded = 0;        ///< folded triangles after the iteration (§7.1)
  double min_angle_deg = 0;  ///< after the iteration
  bool done = false;         ///< folded == 0 and min angle > options.min_angle_deg
};

/// One iteration of §7.3: valence flips, WALF of the mesh, smoothing + projection, angle flips.
UntangleIterationResult untangle_iteration(TriMesh& mesh, const UntangleOptions& options);

struct UntangleResult {
  int iterations = 0;
  int64_t folded_before = 0, folded_after = 0;
  double min_angle_before_deg = 0, min_angle_after_deg = 0;
  bool success = false;  ///< stopped because done, not by the iteration cap
};

/// The §7.3 loop. `on_iteration(k, result)` is called after iteration k (1-based) and may
/// throw (e.g. Cancelled) to stop.
/// @pre triangle mesh without deleted elements, no non-manifold vertices.
UntangleResult untangle(TriMesh& mesh, const UntangleOptions& options = {},
                        const std::function<void(int, const UntangleIterationResult&)>&
                            on_iteration = {});

}  // namespace remesh::untangle

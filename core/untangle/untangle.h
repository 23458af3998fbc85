#pragma once
/// @file untangle.h
/// Untangling of mildly folded meshes (docs/ALGORITHMS.md §7, paper §4.2): weighted Laplacian
/// smoothing with projection onto the reconstruction of the old mesh (WALF by default, or
/// any fitting::Reconstruction, e.g. a fixed reference, §2.4), interleaved with valence flips
/// (before) and angle flips (after), until no fold is left and the minimum angle is > 5 deg.

#include <cstdint>
#include <functional>
#include <vector>

#include "core/fitting/reconstruction.h"
#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"
#include "core/ops/edge_flip.h"
#include "core/optimize/smoothing.h"

namespace remesh::untangle {

// The smoothing step lives in core/optimize (the optimizer uses it below 5 deg, §4.8).
using optimize::laplacian_displacement;
using optimize::SmoothingResult;
using optimize::smoothing_step;

struct UntangleOptions {
  fitting::FitOptions fit;  ///< the default WALF (built on the mesh at each iteration's start)
  int max_iterations = 50;       ///< §7.3 cap [ours]
  double min_angle_deg = 5;      ///< done when no fold and min angle above this
  int threads = 0;               ///< 0 = the default, resolve_threads
  ops::FlipPolicy flip_policy;   ///< which edges may flip (boundary never)
  const std::vector<char>* locked = nullptr;  ///< extra fixed vertices, optional
  /// Builds the reconstruction of each iteration on the mesh after the valence flips (as
  /// optimize::OptimizeOptions::reconstruction). Empty: the WALF of the mesh with `fit`.
  fitting::ReconstructionFactory reconstruction;
};

struct UntangleIterationResult {
  int64_t valence_flips = 0, angle_flips = 0;
  SmoothingResult smoothing;
  int64_t folded = 0;        ///< folded triangles after the iteration (§7.1)
  double min_angle_deg = 0;  ///< after the iteration
  bool done = false;         ///< folded == 0 and min angle > options.min_angle_deg
};

/// One iteration of §7.3: valence flips, reconstruction of the mesh, smoothing + projection,
/// angle flips.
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

#pragma once
/// @file pipeline.h
/// The job pipeline (docs/ARCHITECTURE.md §3): the only module that knows all stages. The CLI's
/// `run`, the server's workers and the tests all drive it through run_pipeline().

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh/repair.h"
#include "core/refine/high_order_mesh.h"
#include "core/mesh/tri_mesh.h"
#include "core/pipeline/metrics.h"
#include "core/util/cancel.h"

namespace remesh::pipeline {

enum class Projection { walf, linear, walton, none };
enum class RefineOrder { none, quadratic, cubic };
/// Which reconstruction the untangle (fold-free input), optimize and adapt stages put moved and
/// new points on (docs/ALGORITHMS.md §2.4).
/// input [ours, default]: the WALF (or faceted, for linear) reconstruction of the job's input,
///   built once, so errors do not accumulate over the iterations; after untangling a folded
///   input, that of the untangled mesh. Walton's projection always uses `iteration`.
/// iteration [paper]: the reconstruction of the mesh at the start of every outer iteration.
enum class ReferenceSurface { input, iteration };

Projection parse_projection(std::string_view s);   ///< @throws InvalidInput naming "projection"
std::string_view projection_name(Projection p);
RefineOrder parse_refine(std::string_view s);      ///< @throws InvalidInput naming "refine"
ReferenceSurface parse_surface(std::string_view s);  ///< @throws InvalidInput naming "surface"
std::string_view surface_name(ReferenceSurface s);

struct JobOptions {
  int optimize_iterations = 0;   ///< outer iterations of variational optimization (with flips)
  bool untangle = false;         ///< force untangling (it also runs when folds are found)
  bool adapt = false;            ///< split/collapse towards the target edge length
  double target_edge = 0;        ///< absolute target edge length h (adapt)
  double target_edge_rel = 0;    ///< or h = this x the input's mean edge length
  RefineOrder refine = RefineOrder::none;  ///< 6- or 10-node output
  int degree = 2;                ///< fitting degree 1..6
  Projection projection = Projection::walf;
  ReferenceSurface surface = ReferenceSurface::input;  ///< what points are put on
  std::string reference;         ///< analytic reference spec ("" = none), see shapes
  double evolve_time = 0;        ///< mean-curvature flow end time (0 = no evolve stage)
  double evolve_dt = 0;          ///< time step (0 = automatic: 0.1 h_mean^2, raised to fit max_iterations)
  int adapt_every = 5;           ///< evolve: adapt/optimize every K steps
  int max_iterations = 1000;     ///< cap on the total iterations of all stages (limit)
  /// Repair stage first (core/mesh/repair.h), lossless, each action a warning and counted in
  /// the input metrics' `repaired`; off: non-manifold or mis-oriented input is refused.
  bool repair = true;
  /// Feature detection (core/features/features.h): interior edges whose face normals differ by
  /// more than this are creases (0 = none detected); boundary edges are always features.
  double feature_angle_deg = 60;
  /// Explicit feature edges: pairs of vertex indices of the (repaired) input mesh.
  std::vector<std::pair<int, int>> feature_edges;
  /// Error-driven sizing (core/adapt/sizing.h): adapt so that the output's triangles are within
  /// this distance of the surface (absolute; or tolerance_rel x the input's bounding-box
  /// diagonal); either one turns the adapt stage on, with the local target edge from the
  /// curvature instead of target_edge.
  double tolerance = 0;
  double tolerance_rel = 0;
  double min_edge = 0;    ///< sizing: smallest target edge (0 = 1e-3 x the diagonal)
  double max_edge = 0;    ///< sizing: largest target edge (0 = 0.2 x the diagonal)
  double gradation = 1.5; ///< sizing: neighbouring sizes grow by at most (gradation - 1) x distance
};

/// Whether the job runs the adapt stage (adapt, or a tolerance).
inline bool adapts(const JobOptions& o) { return o.adapt || o.tolerance > 0 || o.tolerance_rel > 0; }

/// Checks every option; @throws InvalidInput naming the parameter and the allowed range.
void validate_options(const JobOptions& options);

/// 6-/10-node elements of a refined (curved) mesh (defined with the refine stage).
using HighOrderMesh = refine::HighOrderMesh;

struct JobResult {
  TriMesh mesh;
  std::vector<IterationMetrics> history;  ///< every iteration, as passed to the callback
  IterationMetrics summary;
  std::vector<StageTiming> timings;
  std::optional<HighOrderMesh> refined;
  std::vector<std::string> warnings;
};

using ProgressCallback = std::function<void(const IterationMetrics&)>;

/// Runs the job's stages on `mesh`. The callback receives the metrics of the input
/// (stage "input") and of every iteration; `cancel` is polled between iterations.
/// @throws InvalidInput (bad options, bad mesh), TopologyError (non-manifold), Cancelled,
///         LimitExceeded.
JobResult run_pipeline(TriMesh mesh, const JobOptions& options,
                       const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);
/// The same, for a mesh from a decoder that repaired it when options.repair
/// (io::DecodeOptions::repair = options.repair): the repair stage reports `decode_repairs`
/// instead of making a second pass over the mesh.
JobResult run_pipeline(TriMesh mesh, const JobOptions& options, const RepairReport& decode_repairs,
                       const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace remesh::pipeline

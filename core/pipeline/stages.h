#pragma once
/// @file stages.h
/// The pipeline's stages as separate functions over one shared StageContext, so adding a
/// stage (adapt, refine, evolve) is one more run_*_stage function and one line in
/// run_pipeline(). Each stage calls begin_iteration() before and report() after every
/// iteration: that measures, records the history, calls the progress callback, polls the
/// cancel token and enforces JobOptions::max_iterations.

#include <chrono>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/adapt/sizing.h"
#include "core/evolve/mcf.h"
#include "core/optimize/optimize.h"
#include "core/pipeline/measure.h"
#include "core/pipeline/pipeline.h"

namespace remesh::pipeline {

/// The stages run_pipeline can run, by the name their metrics records and timings carry
/// (IterationMetrics::stage; the other names are "input" and "summary"), in the order of
/// docs/ARCHITECTURE.md §3. The server's GetServerInfo lists these.
const std::vector<std::string>& stage_names();

struct StageContext {
  const JobOptions& options;
  MeasureContext measure;
  const ProgressCallback& progress;
  const CancelToken* cancel = nullptr;
  JobResult& result;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  int iterations_used = 0;  ///< iterations of all stages so far (max_iterations applies)
  int64_t repaired = 0;     ///< repair actions, reported in the "input" record

  double elapsed() const;
  /// @throws Cancelled when the token is set; LimitExceeded past options.max_iterations.
  void begin_iteration(const std::string& stage);
  /// Measures `mesh`, appends to the history and calls the progress callback.
  /// @throws Cancelled when the token is set after the iteration.
  const IterationMetrics& report(const TriMesh& mesh, const std::string& stage, int iteration,
                                 double max_displacement = 0,
                                 const fitting::SurfaceFitter* current_fitter = nullptr);
  /// Records `m` (the metrics of a state put back) again as `stage` `iteration`, so that the
  /// history's last record describes the mesh; calls the progress callback.
  void record_again(IterationMetrics m, const std::string& stage, int iteration);
  /// Appends a StageTiming.
  void time_stage(const std::string& stage, double seconds, int iterations);
};

/// The best state a stage has seen: fewest folds, then the largest minimum angle. Stages
/// offer the mesh they received (iteration 0) and each iteration's result, and keep_best()
/// puts the best back, so no stage returns a mesh worse than the best it had.
struct BestState {
  TriMesh mesh;
  IterationMetrics metrics;
  int iteration = -1;
  bool has() const { return iteration >= 0; }
  /// (-folded, min angle): larger is better.
  static std::pair<int64_t, double> score(const IterationMetrics& m) {
    return {-m.folded, m.min_angle_deg};
  }
  /// Keeps a copy of `mesh` when it is at least as good as the best so far (ties go to the
  /// later, more optimized state); @return whether it did.
  bool offer(const TriMesh& mesh, const IterationMetrics& m, int iteration);
};
/// When the best state is not the last iteration's: puts it back, records its metrics again
/// (history and progress, so the summary describes the output) and warns.
void keep_best(TriMesh& mesh, BestState& best, StageContext& context, const std::string& stage,
               int last_iteration);

/// The optimizer's projection for the job's projection method.
/// @throws InvalidInput for methods the optimizer cannot use.
optimize::ProjectionKind projection_kind(Projection p);

/// For projection methods that the optimizer does not know (Walton–Meek): a factory building
/// the method's surface on the mesh at the start of each step; empty otherwise.
optimize::StepSurfaceFactory step_surface_factory(const JobOptions& options);

/// Fitting options of the job (degree) for the per-iteration reconstructions.
fitting::FitOptions job_fit_options(const JobOptions& options);

/// Untangling (docs/ALGORITHMS.md §7) when forced or when the mesh has folds or angles < 5 deg.
void run_untangle_stage(TriMesh& mesh, StageContext& context);
/// options.optimize_iterations outer iterations of §0 (stops early on rejection/convergence).
void run_optimize_stage(TriMesh& mesh, StageContext& context);

/// The target edge length h of an adapt job (absolute, or relative to the input's mean edge).
/// @throws InvalidInput when it does not resolve to a positive length.
double target_edge_length(const JobOptions& options, double input_mean_edge);
/// The job's absolute sizing tolerance (tolerance, or tolerance_rel x the bounding-box
/// diagonal of `mesh`); 0 without one.
double sizing_tolerance(const JobOptions& options, const TriMesh& mesh);
/// Optimizer options of the job (fit degree, projection).
optimize::OptimizeOptions stage_optimize_options(const JobOptions& options);
/// One adaptation (split/contract with the job's point placement) followed by up to
/// `optimize_steps` outer optimization iterations (flips + variational step).
/// `reference` (optional): the fixed reconstruction that new and moved points go onto
/// (ReferenceSurface::input); nullptr: reconstructions of the mesh as it is.
/// `max_vertices` (0 = none): adaptation stops after the round that exceeds it.
/// `curves` (optional): the feature curves feature vertices slide along (nullptr: those of
/// the mesh as it is).
/// `sizing` (optional): error-driven sizing (the local target edge; h is then only the base the
/// thresholds scale from), with `tolerance` its eps: after adaptation of a flat output, the
/// longest edge of every triangle farther than 0.9 eps from `reference` (at face_samples) is
/// split, for up to 3 rounds.
void adapt_and_optimize(TriMesh& mesh, const JobOptions& options, double h, int optimize_steps,
                        const fitting::SurfaceFitter* reference, int64_t max_vertices = 0,
                        const features::FeatureCurves* curves = nullptr,
                        const adapt::SizingField* sizing = nullptr, double tolerance = 0);

/// The fixed reconstruction a stage projects onto (ReferenceSurface::input): the pipeline
/// input's when it is fold-free (and, with same_vertices, has the mesh's vertex and face
/// counts), else one built on `mesh` and kept in `own`. nullptr for ReferenceSurface::
/// iteration, the walton and none projections, and a mesh with folded triangles.
const fitting::SurfaceFitter* stage_reference(const TriMesh& mesh, const StageContext& ctx,
                                              bool same_vertices,
                                              std::unique_ptr<fitting::SurfaceFitter>& own);
/// Adaptation interleaved with optimization (docs/ALGORITHMS.md §0): optimize_iterations (or 5)
/// outer iterations of adapt + flips + variational step, when options.adapt.
void run_adapt_stage(TriMesh& mesh, StageContext& context, double input_mean_edge);
/// The §11.4 remesh hook of the evolve stage: adapt_and_optimize to the requested h and
/// degree, with the job's other options.
evolve::RemeshHook evolve_remesh_hook(const JobOptions& options, int optimize_steps = 3);
/// Mean-curvature flow to options.evolve_time (§11), adapting every adapt_every steps when
/// options.adapt; one "evolve" metrics record per time step.
void run_evolve_stage(TriMesh& mesh, StageContext& context);
/// 6-/10-node elements on the job's reconstruction (§8) into result.refined.
void run_refine_stage(TriMesh& mesh, StageContext& context);

}  // namespace remesh::pipeline

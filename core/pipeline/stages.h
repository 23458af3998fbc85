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
#include "core/fitting/reconstruction.h"
#include "core/optimize/optimize.h"
#include "core/pipeline/measure.h"
#include "core/pipeline/pipeline.h"

namespace remesh::pipeline {

/// "%.6g" for messages: 1e-09, 2.5e+17 (std::to_string prints 1e-9 as 0.000000 and 1e300
/// with 300 digits).
std::string num(double x);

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
  /// Whether the job's input has self-intersecting pairs (its record's count), the hint
  /// optimize::OptimizeOptions::expect_intersections.
  bool input_intersects() const;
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

/// The reconstruction of the job's projection method (the one mapping of Projection).
fitting::ReconstructionKind reconstruction_kind(Projection p);

/// The reconstruction each optimize or untangle step builds on the mesh at its start: the
/// job's reconstruction with the job's fits (job_fit_options; Walton–Meek: its own), or, with
/// `reference` (not walton), the mesh mapped onto that fixed reconstruction (§2.4), each
/// vertex's search starting from its last location when `hints` (the mesh keeps the
/// reference's vertices), else spatial. `reference` must outlive the factory.
fitting::ReconstructionFactory step_reconstruction(const JobOptions& options,
                                                   const fitting::SurfaceFitter* reference = nullptr,
                                                   bool hints = true);

/// Fitting options of the job (degree) for the per-iteration reconstructions.
fitting::FitOptions job_fit_options(const JobOptions& options);

/// Untangling (docs/ALGORITHMS.md §7) when forced or when the mesh has folds or angles < 5 deg.
void run_untangle_stage(TriMesh& mesh, StageContext& context);
/// options.optimize_iterations outer iterations of §0 (stops early on rejection/convergence).
void run_optimize_stage(TriMesh& mesh, StageContext& context);

/// Takes back what the optimize or adapt stage cut off [ours]: output vertices move onto the
/// input vertices over half an edge (the input's mean edge, or the adapt stage's target when
/// coarser) from the mesh (adapt::cover, every move guarded; no angle below the mesh's
/// smallest); not with a sizing tolerance, curved output or evolve. When any moved, the mesh
/// is measured again as the last record's stage and iteration. Measured on stanford-bunny's rims (a hole's flat
/// fill meets the scan at 85 deg, too short a piece to be a crease): an input vertex 0.65 mean
/// edges from the output.
void cover_input(TriMesh& mesh, StageContext& context);

/// The target edge length h of an adapt job (absolute, or relative to the input's mean edge).
/// @throws InvalidInput when it does not resolve to a positive length.
double target_edge_length(const JobOptions& options, double input_mean_edge);
/// The job's absolute sizing tolerance (tolerance, or tolerance_rel x the bounding-box
/// diagonal of `mesh`); 0 without one.
double sizing_tolerance(const JobOptions& options, const TriMesh& mesh);
/// Optimizer options of the job (fit degree; reconstruction: step_reconstruction(options,
/// reference, hints)).
optimize::OptimizeOptions stage_optimize_options(const JobOptions& options,
                                                 const fitting::SurfaceFitter* reference = nullptr,
                                                 bool hints = true);
/// What one adapt_and_optimize call works with besides the job's options.
struct AdaptPass {
  double h = 0;            ///< target edge length (with `sizing`: the base its thresholds scale from)
  int optimize_steps = 0;  ///< outer optimization iterations after the adaptation
  /// The fixed reconstruction that new and moved points go onto (ReferenceSurface::input; it
  /// must outlive the call); nullptr, and for walton (its patches are rebuilt on the mesh):
  /// reconstructions of the mesh as it is.
  const fitting::SurfaceFitter* reference = nullptr;
  int64_t max_vertices = 0;  ///< adaptation stops after the round that exceeds it (0 = none)
  /// The feature curves feature vertices slide along (nullptr: those of the mesh as it is).
  const features::FeatureCurves* curves = nullptr;
  /// Error-driven sizing (the local target edge), with `tolerance` its eps: after adaptation
  /// of a flat output, the longest edge of every triangle farther than 0.9 eps from
  /// `reference` (at face_samples) is split, for up to 3 rounds. nullptr: h everywhere.
  const adapt::SizingField* sizing = nullptr;
  double tolerance = 0;
  /// Every split and contraction guarded (adapt::AdaptOptions::guarded).
  bool guarded = false;
  /// optimize::OptimizeOptions::expect_intersections (a hint of cost).
  bool expect_intersections = false;
  /// No split or contraction within frozen_radius of these points (adapt::AdaptOptions::frozen).
  std::vector<Vec3> frozen_at;
  double frozen_radius = 0;
};
/// One adaptation (split/contract, new points on the job's reconstruction) followed by up to
/// `pass.optimize_steps` outer optimization iterations (flips + variational step).
/// @throws InvalidInput for the projection none (adaptation needs a reconstruction).
void adapt_and_optimize(TriMesh& mesh, const JobOptions& options, const AdaptPass& pass);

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

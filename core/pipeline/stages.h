#pragma once
/// @file stages.h
/// The pipeline's stages as separate functions over one shared StageContext, so adding a
/// stage (adapt, refine, evolve) is one more run_*_stage function and one line in
/// run_pipeline(). Each stage calls begin_iteration() before and report() after every
/// iteration: that measures, records the history, calls the progress callback, polls the
/// cancel token and enforces JobOptions::max_iterations.

#include <chrono>
#include <string>

#include "core/pipeline/measure.h"
#include "core/pipeline/pipeline.h"

namespace remesh::pipeline {

struct StageContext {
  const JobOptions& options;
  MeasureContext measure;
  const ProgressCallback& progress;
  const CancelToken* cancel = nullptr;
  JobResult& result;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  int iterations_used = 0;  ///< iterations of all stages so far (max_iterations applies)

  double elapsed() const;
  /// @throws Cancelled when the token is set; LimitExceeded past options.max_iterations.
  void begin_iteration(const std::string& stage);
  /// Measures `mesh`, appends to the history and calls the progress callback.
  /// @throws Cancelled when the token is set after the iteration.
  const IterationMetrics& report(const TriMesh& mesh, const std::string& stage, int iteration,
                                 double max_displacement = 0,
                                 const fitting::SurfaceFitter* current_fitter = nullptr);
  /// Appends a StageTiming.
  void time_stage(const std::string& stage, double seconds, int iterations);
};

/// Fitting options of the job (degree) for the per-iteration reconstructions.
fitting::FitOptions job_fit_options(const JobOptions& options);

/// Untangling (ALGORITHMS.md §7) when forced or when the mesh has folds or angles < 5 deg.
void run_untangle_stage(TriMesh& mesh, StageContext& context);
/// options.optimize_iterations outer iterations of §0 (stops early on rejection/convergence).
void run_optimize_stage(TriMesh& mesh, StageContext& context);

}  // namespace remesh::pipeline

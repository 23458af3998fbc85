#include "core/pipeline/pipeline.h"

#include <chrono>

#include "core/quality/quality.h"
#include "core/util/errors.h"

namespace remesh::pipeline {
namespace {

IterationMetrics measure(const TriMesh& mesh, const std::string& stage, int iteration,
                         double elapsed) {
  const auto q = quality::quality_report(mesh);
  IterationMetrics m;
  m.stage = stage;
  m.iteration = iteration;
  m.vertices = q.vertices;
  m.faces = q.faces;
  m.min_angle_deg = q.min_angle_deg;
  m.max_angle_deg = q.max_angle_deg;
  m.valence_min = q.valence_min;
  m.valence_max = q.valence_max;
  m.folded = q.folded;
  m.energy = q.energy;
  m.elapsed_s = elapsed;
  return m;
}

}  // namespace

// Minimal pipeline: measures the input. Stages are added by their modules.
JobResult run_pipeline(TriMesh mesh, const JobOptions& options, const ProgressCallback& progress,
                       const CancelToken* cancel) {
  validate_options(options);
  if (mesh.n_faces() == 0) throw InvalidInput("mesh: no faces");
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  if (cancel && cancel->is_cancelled()) throw Cancelled("job cancelled before start");
  if (options.optimize_iterations > 0 || options.untangle || options.adapt ||
      options.refine != RefineOrder::none || options.evolve_time > 0)
    throw InvalidInput("stages: not available in this build");
  JobResult r;
  auto m = measure(mesh, "input", 0, elapsed());
  r.history.push_back(m);
  if (progress) progress(m);
  r.summary = m;
  r.summary.stage = "summary";
  r.mesh = std::move(mesh);
  return r;
}

}  // namespace remesh::pipeline

#include "core/pipeline/pipeline.h"

#include <memory>
#include <optional>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/validate.h"
#include "core/pipeline/stages.h"
#include "core/shapes/implicit_surface.h"
#include "core/util/errors.h"

namespace remesh::pipeline {
namespace {

// Refuses what the stages cannot work on: non-manifold or inconsistently oriented meshes
// (TopologyError) and non-finite coordinates (InvalidInput). Other issues become warnings.
void check_input(const TriMesh& mesh, std::vector<std::string>& warnings) {
  if (mesh.n_faces() == 0) throw InvalidInput("mesh: no faces");
  const auto rep = validate(mesh);
  for (const auto& issue : rep.issues) {
    switch (issue.kind) {
      case IssueKind::kNonManifoldEdge:
      case IssueKind::kNonManifoldVertex:
      case IssueKind::kInconsistentOrientation:
        throw TopologyError("mesh: non-manifold input refused: " + issue.message + " (" +
                            std::to_string(rep.n_errors) + " errors in total)");
      case IssueKind::kNonFiniteCoordinate:
        throw InvalidInput("mesh: " + issue.message);
      default: break;
    }
  }
  if (rep.n_issues > 0) warnings.push_back("input: " + rep.summary());
}

bool stage_requested(const JobOptions& o) {
  return o.optimize_iterations > 0 || o.untangle || o.adapt || o.refine != RefineOrder::none ||
         o.evolve_time > 0;
}

}  // namespace

JobResult run_pipeline(TriMesh mesh, const JobOptions& options, const ProgressCallback& progress,
                       const CancelToken* cancel) {
  validate_options(options);
  JobResult result;
  StageContext ctx{.options = options, .measure = {}, .progress = progress, .cancel = cancel,
                   .result = result};
  if (cancel && cancel->is_cancelled()) throw Cancelled("job cancelled before start");
  if (mesh.has_vertex_status() && mesh.has_face_status() && mesh.has_edge_status())
    mesh.garbage_collection();
  check_input(mesh, result.warnings);
  // Stages this build does not have: refused up front, before any work.
  if (options.adapt) throw InvalidInput("adapt: not available in this build");
  if (options.refine != RefineOrder::none) throw InvalidInput("refine: not available in this build");
  if (options.evolve_time > 0) throw InvalidInput("evolve: not available in this build");
  if (options.projection == Projection::walton && stage_requested(options))
    throw InvalidInput("projection walton: not available");

  // Input metrics, with the WALF of the input (dist_to_input_*) and the reference (ref_*).
  std::unique_ptr<shapes::ImplicitSurface> reference;
  if (!options.reference.empty()) reference = shapes::parse_reference(options.reference);
  const double t_in = ctx.elapsed();
  ctx.measure.fit = job_fit_options(options);
  const fitting::SurfaceFitter input_fitter(mesh, ctx.measure.fit);
  ctx.measure.input_fitter = &input_fitter;
  ctx.measure.reference = reference.get();
  ctx.report(mesh, "input", 0, 0, &input_fitter);
  ctx.time_stage("input", ctx.elapsed() - t_in, 0);

  // Stages in the order of ALGORITHMS.md §0.
  if (options.untangle || options.optimize_iterations > 0) run_untangle_stage(mesh, ctx);
  run_optimize_stage(mesh, ctx);

  result.summary = result.history.back();
  result.summary.stage = "summary";
  result.summary.elapsed_s = ctx.elapsed();
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace remesh::pipeline

#include "core/pipeline/pipeline.h"

#include <memory>
#include <optional>

#include "core/features/features.h"
#include "core/fitting/surface_fitter.h"
#include "core/mesh/repair.h"
#include "core/mesh/validate.h"
#include "core/quality/quality.h"
#include "core/quality/self_intersection.h"
#include "core/pipeline/attribute_stage.h"
#include "core/pipeline/stages.h"
#include "core/shapes/implicit_surface.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"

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

/// `decoded`: the repairs its decoder made (the mesh needs no second pass), or nullptr.
JobResult run(TriMesh mesh, const JobOptions& options, const RepairReport* decoded,
              const ProgressCallback& progress, const CancelToken* cancel) {
  validate_options(options);
  const DefaultThreads threads_scope(options.threads);  // every loop of the job, 0 or not given
  JobResult result;
  StageContext ctx{.options = options, .measure = {}, .progress = progress, .cancel = cancel,
                   .result = result};
  if (cancel && cancel->is_cancelled()) throw Cancelled("job cancelled before start");
  if (mesh.has_vertex_status() && mesh.has_face_status() && mesh.has_edge_status())
    mesh.garbage_collection();
  // The attributes (colours, UVs, normals, groups) are set aside: the stages work on the
  // positions, and the output's values are fitted from the input's at the end.
  InputAttributes attributes = take_attributes(mesh, options.keep_attributes);
  std::optional<TriMesh> before_repair;
  if (!attributes.empty() && options.repair && !decoded) before_repair = mesh;
  if (options.repair) {  // the repair stage: first, lossless, every action reported
    if (mesh.n_faces() == 0) throw InvalidInput("mesh: no faces");
    const RepairReport repairs = decoded ? *decoded : repair_mesh(mesh);
    if (!options.feature_edges.empty() &&
        (repairs.vertices_welded > 0 || repairs.unreferenced_vertices_removed > 0))
      throw InvalidInput("feature_edges: the repair renumbered the input's vertices (" +
                         std::to_string(repairs.vertices_welded) + " welded, " +
                         std::to_string(repairs.unreferenced_vertices_removed) +
                         " unreferenced removed), so the explicit feature edges' indices no "
                         "longer apply; give the features of a clean mesh or turn repair off");
    for (auto& w : repairs.describe()) result.warnings.push_back(std::move(w));
    ctx.repaired = repairs.actions();
    // Repair keeps positions but may weld, split or drop vertices and faces.
    if (before_repair && repairs.actions() > 0) remap_after_repair(attributes, *before_repair, mesh);
    before_repair.reset();
  }
  check_input(mesh, result.warnings);
  // The feature model: creases by angle, explicit edges, boundaries; corners never move.
  features::FeatureOptions fo;
  fo.feature_angle_deg = options.feature_angle_deg;
  fo.tip_defect_deg = options.tip_defect_deg;
  fo.edges = options.feature_edges;
  for (const auto& e : attribute_feature_edges(mesh, attributes)) fo.edges.push_back(e);
  const auto features = features::mark_features(mesh, fo);
  if (features.dropped_short > 0)
    result.warnings.push_back("features: " + std::to_string(features.dropped_short) +
                              " sharp edges are not treated as creases (pieces of fewer than " +
                              std::to_string(fo.min_detected_chain) +
                              " edges, or that zigzag: noise)");
  if (adapts(options) && options.projection == Projection::none)
    throw InvalidInput("projection none: adaptation needs a point placement (walf, linear, walton)");

  // Input metrics, with the WALF of the input (dist_to_input_*) and the reference (ref_*).
  std::unique_ptr<shapes::ImplicitSurface> reference;
  if (!options.reference.empty()) reference = shapes::parse_reference(options.reference);
  const double t_in = ctx.elapsed();
  ctx.measure.fit = job_fit_options(options);
  ctx.measure.faceted = options.tolerance > 0 || options.tolerance_rel > 0;
  const fitting::SurfaceFitter input_fitter(mesh, ctx.measure.fit);
  ctx.measure.input_fitter = &input_fitter;
  ctx.measure.reference = reference.get();
  ctx.report(mesh, "input", 0, 0, &input_fitter);
  ctx.time_stage("input", ctx.elapsed() - t_in, 0);

  // Stages in the order of docs/ALGORITHMS.md §0.
  if (options.untangle || options.optimize_iterations > 0 || adapts(options))
    run_untangle_stage(mesh, ctx);
  if (adapts(options))
    run_adapt_stage(mesh, ctx, quality::mean_edge_length(mesh));  // interleaves optimization
  else
    run_optimize_stage(mesh, ctx);
  if (adapts(options) || options.optimize_iterations > 0) cover_input(mesh, ctx);
  run_evolve_stage(mesh, ctx);
  run_refine_stage(mesh, ctx);

  if (!attributes.empty()) {  // docs/ALGORITHMS.md §2.5
    const double t_attr = ctx.elapsed();
    put_attributes(mesh, attributes, input_fitter, ctx.measure.fit.threads);
    ctx.time_stage("attributes", ctx.elapsed() - t_attr, 0);
  }
  result.summary = result.history.back();
  result.summary.stage = "summary";
  result.summary.self_intersections = quality::count_self_intersections(mesh, ctx.measure.fit.threads);
  result.summary.elapsed_s = ctx.elapsed();
  result.mesh = std::move(mesh);
  return result;
}

}  // namespace

JobResult run_pipeline(TriMesh mesh, const JobOptions& options, const ProgressCallback& progress,
                       const CancelToken* cancel) {
  return run(std::move(mesh), options, nullptr, progress, cancel);
}

JobResult run_pipeline(TriMesh mesh, const JobOptions& options, const RepairReport& decode_repairs,
                       const ProgressCallback& progress, const CancelToken* cancel) {
  return run(std::move(mesh), options, &decode_repairs, progress, cancel);
}

}  // namespace remesh::pipeline

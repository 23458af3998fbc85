#include "core/pipeline/stages.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <string>
#include <utility>

#include "core/adapt/cover.h"
#include "core/fitting/surface_fitter.h"
#include "core/features/feature_curves.h"
#include "core/features/features.h"
#include "core/optimize/optimize.h"
#include "core/quality/quality.h"
#include "core/quality/self_intersection.h"
#include "core/untangle/untangle.h"
#include "core/util/errors.h"

namespace remesh::pipeline {

const std::vector<std::string>& stage_names() {
  static const std::vector<std::string> names{"untangle", "optimize", "adapt", "refine",
                                              "evolve", "attributes"};
  return names;
}

fitting::ReconstructionKind reconstruction_kind(Projection p) {
  switch (p) {
    case Projection::walf: return fitting::ReconstructionKind::walf;
    case Projection::linear: return fitting::ReconstructionKind::linear;
    case Projection::walton: return fitting::ReconstructionKind::walton;
    case Projection::none: return fitting::ReconstructionKind::none;
  }
  throw InvalidInput("projection: unknown method");
}

fitting::ReconstructionFactory step_reconstruction(const JobOptions& options,
                                                   const fitting::SurfaceFitter* reference,
                                                   bool hints) {
  const auto kind = reconstruction_kind(options.projection);
  if (reference && kind != fitting::ReconstructionKind::walton)  // not owned: outlives the stage
    return fitting::reference_reconstruction(
        std::shared_ptr<const fitting::SurfaceFitter>(reference, [](const auto*) {}), kind, hints,
        /*copy_domain=*/false);
  return fitting::reconstruction_factory(kind, job_fit_options(options));
}

double StageContext::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

void StageContext::begin_iteration(const std::string& stage) {
  if (cancel && cancel->is_cancelled()) throw Cancelled("job cancelled during " + stage);
  if (iterations_used >= options.max_iterations)
    throw LimitExceeded("max_iterations: " + stage + " would exceed the limit of " +
                        std::to_string(options.max_iterations) + " iterations");
  ++iterations_used;
}

const IterationMetrics& StageContext::report(const TriMesh& mesh, const std::string& stage,
                                             int iteration, double max_displacement,
                                             const fitting::SurfaceFitter* current_fitter) {
  result.history.push_back(
      pipeline::measure(mesh, measure, stage, iteration, elapsed(), max_displacement, current_fitter));
  if (stage == "input") {
    result.history.back().repaired = repaired;
    result.history.back().self_intersections =
        quality::count_self_intersections(mesh, measure.fit.threads);
  }
  if (progress) progress(result.history.back());
  if (cancel && cancel->is_cancelled()) throw Cancelled("job cancelled during " + stage);
  return result.history.back();
}

void StageContext::record_again(IterationMetrics m, const std::string& stage, int iteration) {
  m.stage = stage;
  m.iteration = iteration;
  m.elapsed_s = elapsed();
  m.self_intersections.reset();  // input and summary records only
  result.history.push_back(std::move(m));
  if (progress) progress(result.history.back());
}

bool StageContext::input_intersects() const {
  return !result.history.empty() && result.history.front().self_intersections.value_or(0) > 0;
}

void StageContext::time_stage(const std::string& stage, double seconds, int iterations) {
  result.timings.push_back({stage, seconds, iterations});
}

bool BestState::offer(const TriMesh& m, const IterationMetrics& metrics_of_m, int it) {
  if (has() && score(metrics_of_m) < score(metrics)) return false;  // ties: the later state
  mesh = m;
  metrics = metrics_of_m;
  iteration = it;
  return true;
}

void keep_best(TriMesh& mesh, BestState& best, StageContext& ctx, const std::string& stage,
               int last_iteration) {
  if (!best.has() || best.iteration == last_iteration) return;
  ctx.result.warnings.push_back(
      stage + ": the mesh of iteration " + std::to_string(best.iteration) +
      " (0 = the stage's input) is kept, the best state seen (" + std::to_string(best.metrics.folded) +
      " folded, min angle " + std::to_string(best.metrics.min_angle_deg) + " deg; the last had " +
      std::to_string(ctx.result.history.back().folded) + " folded, " +
      std::to_string(ctx.result.history.back().min_angle_deg) + " deg)");
  mesh = std::move(best.mesh);
  ctx.record_again(best.metrics, stage, last_iteration);
  best = BestState{};
}

fitting::FitOptions job_fit_options(const JobOptions& options) {
  fitting::FitOptions f;
  f.degree = options.degree;
  f.one_sided = true;  // fits never reach across a feature edge (features.h)
  return f;
}

optimize::OptimizeOptions stage_optimize_options(const JobOptions& options,
                                                 const fitting::SurfaceFitter* reference,
                                                 bool hints) {
  optimize::OptimizeOptions oo;
  oo.fit = job_fit_options(options);
  oo.reconstruction = step_reconstruction(options, reference, hints);
  oo.guard_intersections = options.guard_intersections;
  return oo;
}

const fitting::SurfaceFitter* stage_reference(const TriMesh& mesh, const StageContext& ctx,
                                              bool same_vertices,
                                              std::unique_ptr<fitting::SurfaceFitter>& own) {
  const auto p = ctx.options.projection;
  if (ctx.options.surface != ReferenceSurface::input || p == Projection::walton ||
      p == Projection::none || quality::count_folded(mesh) > 0)
    return nullptr;
  const auto* in = ctx.measure.input_fitter;
  if (in && in->options().degree == ctx.options.degree && quality::count_folded(in->mesh()) == 0 &&
      (!same_vertices || (in->source_vertices() == mesh.n_vertices() &&
                          in->mesh().n_faces() == mesh.n_faces())))
    return in;
  own = std::make_unique<fitting::SurfaceFitter>(mesh, job_fit_options(ctx.options));
  return own.get();
}

void run_untangle_stage(TriMesh& mesh, StageContext& ctx) {
  const bool needed = quality::count_folded(mesh) > 0 ||
                      quality::min_angle(mesh) * 180.0 / M_PI < 5.0;
  if (!ctx.options.untangle && !needed) return;
  const double t0 = ctx.elapsed();
  untangle::UntangleOptions uo;
  uo.fit = job_fit_options(ctx.options);
  // A fold-free input that only has small angles: smooth on the input's reconstruction (a
  // folded one gets none: its fits are not trusted).
  std::unique_ptr<fitting::SurfaceFitter> own;
  uo.reconstruction =
      step_reconstruction(ctx.options, stage_reference(mesh, ctx, /*same_vertices=*/true, own));
  // Feature vertices (creases, corners, tips) do not move while untangling.
  const std::vector<char> locked = features::locked_vertices(mesh);
  if (!locked.empty()) uo.locked = &locked;
  // The stage never returns a mesh worse than the best state it has seen (fewest folds, then
  // largest minimum angle), the input included, and gives up after kNoProgress iterations
  // without a new best: on coarse meshes with high-degree fits the iteration can diverge
  // (found by pipeline_fuzz: 26 vertices, 4 folds -> 24 folds and 1e-14 degree slivers after
  // 50 iterations; a 42-vertex sphere at degree 6, 1 fold -> 39 folds).
  // When it started on its own (not --untangle), a state only counts if it keeps the input's
  // worst angle (or 5 deg) and stays within half a mean edge of the input: on real meshes the
  // "folds" are often sharp features (suzanne: 47; reported on a creature's creases: 244),
  // and untangling them flattened the geometry (suzanne: min angle 7.2 -> 0.48 deg, 28.9 away
  // from the input).
  constexpr int kNoProgress = 10;
  // Started on its own, the stage gives up sooner [ours]: on the real meshes where no state
  // beat the input (suzanne, a decimated bunny) every one of the 10 iterations was thrown
  // away, half of the small job's time; where one did (stanford-bunny, beetle-alt, the
  // teapot), it came within the first iterations.
  constexpr int kNoProgressAutomatic = 4;
  const IterationMetrics entry = ctx.result.history.back();
  const double angle_floor = std::min(entry.min_angle_deg, 5.0);
  const double dist_cap = 0.5 * quality::mean_edge_length(mesh);
  const bool automatic = !ctx.options.untangle;
  const int patience = automatic ? kNoProgressAutomatic : kNoProgress;
  auto eligible = [&](const IterationMetrics& m) {
    return !automatic || (m.min_angle_deg >= angle_floor && m.dist_to_input_max <= dist_cap);
  };
  // A fold-free input (started on its own for its small angles) has nothing to untangle: the
  // stage stops as soon as it stops helping (kPatienceFoldFree iterations without raising the
  // minimum angle by kMinGainDeg) and at the first fold it would create, keeping the best
  // state. On a 400k lat-long sphere it had spent 11 iterations changing nothing
  // (0.40 -> 0.40 deg); on the 100k one it made folds (0 -> 4 -> 6 -> 3 -> 0) on the way.
  constexpr int kPatienceFoldFree = 2;
  constexpr double kMinGainDeg = 0.05;
  const bool fold_free_start = automatic && entry.folded == 0;
  BestState best;
  best.offer(mesh, entry, 0);
  auto best_score = BestState::score(entry);
  int last_gain = 0;
  int it = 0;
  bool done = false;
  for (it = 1; it <= uo.max_iterations; ++it) {
    ctx.begin_iteration("untangle");
    const auto r = untangle::untangle_iteration(mesh, uo);
    const IterationMetrics& m = ctx.report(mesh, "untangle", it, r.smoothing.max_displacement);
    const bool ok = eligible(m);
    if (r.done && ok) {
      done = true;
      break;
    }
    if (!fold_free_start) {
      if (!(ok && best.offer(mesh, m, it)) && it - best.iteration >= patience) break;
      continue;
    }
    if (ok) best.offer(mesh, m, it);
    const auto score = BestState::score(m);
    if (ok && score.first == 0 && score.second > best_score.second + kMinGainDeg) {
      best_score = score;
      last_gain = it;
    }
    if (m.folded > 0 || it - last_gain >= kPatienceFoldFree) break;
  }
  const int last = std::min(it, uo.max_iterations);
  if (!done) keep_best(mesh, best, ctx, "untangle", last);
  if (!done && quality::count_folded(mesh) > 0)
    ctx.result.warnings.push_back("untangle: " + std::to_string(quality::count_folded(mesh)) +
                                  " folded triangles left after " + std::to_string(last) +
                                  " iterations");
  ctx.time_stage("untangle", ctx.elapsed() - t0, last);
}

void run_optimize_stage(TriMesh& mesh, StageContext& ctx) {
  const int n = ctx.options.optimize_iterations;
  if (n <= 0) return;
  const double t0 = ctx.elapsed();
  // §2.4 fixed reference: the reconstruction of the mesh entering the stage, when it has no
  // folds (a folded mesh's fits are not trusted beyond one iteration). Measured on the 100k
  // lat-long sphere, 5 iterations at d = 3: max |x| - 1 = 3.4e-9 against 7.0e-7 with the
  // per-iteration WALF, whose errors accumulate where the poles' slivers bunch vertices.
  // The pipeline's input when the mesh still has its vertices, else the mesh entering the
  // stage (an untangled input).
  std::unique_ptr<fitting::SurfaceFitter> own;
  auto oo = stage_optimize_options(ctx.options,
                                   stage_reference(mesh, ctx, /*same_vertices=*/true, own));
  oo.expect_intersections = ctx.input_intersects();
  std::deque<double> energies;
  int done = 0;
  int64_t fallbacks = 0;
  // Quality floor: the stage returns its best state (fewest folds, then the largest minimum
  // angle), never worse than its input: below 27 deg the variational step is accepted without
  // improving the minimum angle (§4.8), and on fandisk 5 such steps went 17.0 -> 12.3 deg.
  BestState best;
  best.offer(mesh, ctx.result.history.back(), 0);
  // Features and open boundaries: their vertices slide along the high-order reconstruction
  // of the stage input's feature curves (corners stay), so triangles there improve too.
  const features::FeatureCurves curves(mesh, ctx.options.degree);
  oo.curves = &curves;
  for (int it = 1; it <= n; ++it) {
    ctx.begin_iteration("optimize");
    const auto r = optimize::optimize_iteration(mesh, oo);
    fallbacks += r.fallbacks;
    const auto& m = ctx.report(mesh, "optimize", it, r.max_displacement);
    best.offer(mesh, m, it);
    done = it;
    if (!r.accepted) break;  // §4.8: the step did not improve the minimum angle
    // §4.8 convergence: E decreased by less than 1e-4 E over 3 iterations.
    energies.push_back(m.energy);
    if (energies.size() > 4) energies.pop_front();
    if (energies.size() == 4 && energies.front() - energies.back() < 1e-4 * energies.back()) break;
  }
  keep_best(mesh, best, ctx, "optimize", done);
  if (fallbacks > 0)
    ctx.result.warnings.push_back("optimize: " + std::to_string(fallbacks) +
                                  " projections needed the locate fallback");
  ctx.time_stage("optimize", ctx.elapsed() - t0, done);
}

std::string num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

void cover_input(TriMesh& mesh, StageContext& ctx) {
  const auto* in = ctx.measure.input_fitter;
  const JobOptions& o = ctx.options;
  // Not where the job sizes its triangles by a distance to the surface (a tolerance, curved
  // elements: the refine stage curves them) or moves the surface (evolve).
  if (!in || ctx.result.history.empty() || ctx.measure.faceted || o.refine != RefineOrder::none ||
      o.evolve_time > 0)
    return;
  const IterationMetrics last = ctx.result.history.back();
  const TriMesh& input = in->mesh();
  // Half an edge of the input, or of the target when it is coarser: a coarse mesh's chords
  // are that far from the input's vertices by design.
  const double h0 = quality::mean_edge_length(input);
  const double h = adapts(o) ? std::max(h0, target_edge_length(o, h0)) : h0;
  const std::vector<char> locked = features::locked_vertices(mesh);
  adapt::CoverOptions co;
  co.radius = 0.5 * h;
  co.min_angle_deg = last.min_angle_deg;
  co.guard_intersections = ctx.options.guard_intersections;
  if (!locked.empty()) co.locked = &locked;
  // Part-way moves go onto the WALF: only where the job's points do (linear and Walton-Meek
  // jobs take whole moves onto input vertices alone, which lie on those surfaces too).
  if (o.projection == Projection::walf) co.surface = in;
  const auto r = adapt::cover(mesh, input, co);
  if (r.moved == 0) return;
  ctx.report(mesh, last.stage, last.iteration);
  ctx.result.warnings.push_back(last.stage + ": " + std::to_string(r.moved) +
                                " vertices moved onto (or towards) input vertices over " +
                                num(co.radius) + " from the mesh (" +
                                std::to_string(r.uncovered_before) + " were that far, " +
                                std::to_string(r.uncovered_after) + " are left)");
}

}  // namespace remesh::pipeline

// Stages that change the vertex set or the element type: adapt (interleaved with
// optimization, docs/ALGORITHMS.md §0/§6), evolve (mean-curvature flow, §11) and refine (§8).
#include <algorithm>
#include <array>
#include <vector>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "core/adapt/adapt.h"
#include "core/adapt/sizing.h"
#include "core/evolve/mcf.h"
#include "core/features/feature_curves.h"
#include "core/optimize/optimize.h"
#include "core/pipeline/stages.h"
#include "core/quality/mesh_distance.h"
#include "core/quality/quality.h"
#include "core/refine/refine.h"
#include "core/util/errors.h"

namespace remesh::pipeline {
namespace {

/// The adapt stage's guarded attempt also puts back the optimization moves that make a
/// triangle's smallest angle worse than it was, under this (OptimizeOptions). Chosen on
/// suzanne, the one real mesh that reaches the attempt: 15-24 deg give it 20.3-21.9 deg (CGAL
/// 19.8), 10 gives 14.9, 26-30 give 18.6, 35 or more stall adaptation (13.5, 8.9).
constexpr double kGuardedAngleDeg = 20;

/// Fit options of the reconstruction that adaptation and refinement place points on: the
/// job's degree, unlike the steps' job_fit_options without one-sided fits; a degree-2 fit
/// for linear (it only locates).
fitting::FitOptions placement_fit(fitting::ReconstructionKind kind, int degree) {
  return {.degree = kind == fitting::ReconstructionKind::linear ? 2 : degree};
}

// Outer iterations of the adapt stage when the job gives no --optimize count.
constexpr int kDefaultAdaptIterations = 5;

}  // namespace

double sizing_tolerance(const JobOptions& options, const TriMesh& mesh) {
  if (options.tolerance > 0) return options.tolerance;
  if (!(options.tolerance_rel > 0)) return 0;
  Eigen::AlignedBox3d box;
  for (VertexHandle v : mesh.vertices()) box.extend(mesh.point(v));
  return options.tolerance_rel * box.diagonal().norm();
}

double target_edge_length(const JobOptions& options, double input_mean_edge) {
  const double h = options.target_edge > 0 ? options.target_edge
                                           : options.target_edge_rel * input_mean_edge;
  if (!(h > 0) || !std::isfinite(h))
    throw InvalidInput("target_edge: resolved target edge length " + num(h) +
                       " is not a positive length");
  return h;
}

namespace {

/// The longest edge of every triangle with a sample point (face_samples) farther than eps from
/// the reference's reconstruction.
std::vector<EdgeHandle> edges_over_tolerance(const TriMesh& mesh, const fitting::SurfaceFitter& ref,
                                             double eps) {
  std::vector<EdgeHandle> out;
  for (FaceHandle f : mesh.faces()) {
    std::array<Vec3, 3> x;
    size_t i = 0;
    for (VertexHandle v : mesh.fv_range(f)) x[i++] = mesh.point(v);
    bool over = false;
    for (const Vec3& p : face_samples(x[0], x[1], x[2]))
      over = over || (ref.project_global(p) - p).norm() > eps;
    if (!over) continue;
    EdgeHandle longest;
    double lmax = -1;
    for (HalfedgeHandle h : mesh.fh_range(f))
      if (const double l = mesh.calc_edge_length(h); l > lmax) lmax = l, longest = mesh.edge_handle(h);
    out.push_back(longest);
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

int refine_order(const JobOptions& options) {
  return options.refine == RefineOrder::quadratic ? 2 : 3;
}

/// Where the refine stage's extra nodes go: the reconstruction of the job's input
/// (ReferenceSurface::input, WALF or linear) when the mesh is fold-free, as the other stages'
/// points do, else the mesh's own: on a coarse sized mesh its own fits are far less accurate
/// (ellipsoid, --tolerance 1e-3 --refine quadratic: 4.0e-3 off with its own, against the
/// input's).
std::unique_ptr<fitting::Reconstruction> refine_reconstruction(const TriMesh& mesh,
                                                               const StageContext& ctx) {
  const auto kind = ctx.options.projection == Projection::none
                        ? fitting::ReconstructionKind::linear
                        : reconstruction_kind(ctx.options.projection);
  const auto* in = ctx.measure.input_fitter;
  const bool on_input = in && ctx.options.surface == ReferenceSurface::input &&
                        kind != fitting::ReconstructionKind::walton &&
                        quality::count_folded(mesh) == 0 && quality::count_folded(in->mesh()) == 0;
  return on_input ? fitting::reference_reconstruction(
                        std::shared_ptr<const fitting::SurfaceFitter>(in, [](const auto*) {}), kind,
                        /*hints=*/false)(mesh)
                  : fitting::make_reconstruction(mesh, kind, placement_fit(kind, ctx.options.degree));
}

/// The curved elements that the refine stage would make of `mesh` and are farther than
/// 0.9 eps from `surface` (at face_samples): a region around each (its corners, with a 20 %
/// margin) with the factor (0.9 eps / error)^(1 / (p + 1)) that its size needs.
std::vector<adapt::SizingField::Shrink> curved_excess(const TriMesh& mesh, const StageContext& ctx,
                                                      const fitting::SurfaceFitter& surface,
                                                      double eps) {
  const int order = refine_order(ctx.options);
  const auto surface_of_nodes = refine_reconstruction(mesh, ctx);
  const auto ho = refine::refine_uniform(mesh, *surface_of_nodes, order);
  const auto samples = face_samples(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1));
  std::vector<adapt::SizingField::Shrink> out;
  for (int e = 0; e < static_cast<int>(ho.elements.size()); ++e) {
    double err = 0;
    for (const Vec3& l : samples) {
      const Vec3 x = refine::evaluate_element(ho, e, l).x;
      err = std::max(err, (x - surface.project_global(x)).norm());
    }
    if (!(err > 0.9 * eps)) continue;
    const Vec3 c = refine::evaluate_element(ho, e, Vec3(1, 1, 1) / 3).x;
    double r = 0;
    for (const Vec3& l : {Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1)})
      r = std::max(r, (refine::evaluate_element(ho, e, l).x - c).norm());
    out.push_back({c, 1.2 * r, std::pow(0.9 * eps / err, 1.0 / (order + 1))});
  }
  return out;
}

}  // namespace

void adapt_and_optimize(TriMesh& mesh, const JobOptions& options, const AdaptPass& pass) {
  const auto kind = reconstruction_kind(options.projection);
  if (kind == fitting::ReconstructionKind::none)
    throw InvalidInput("projection none: adaptation needs a point placement (walf, linear, walton)");
  const double h = pass.h;
  adapt::AdaptOptions ao{.h = h, .degree = options.degree};
  ao.max_vertices = pass.max_vertices;
  ao.contract_boundary = true;  // open boundaries are adapted too (their polyline is kept)
  ao.guarded = pass.guarded;
  if (!pass.frozen_at.empty())
    ao.frozen = [&pass](const Vec3& x) {
      return std::any_of(pass.frozen_at.begin(), pass.frozen_at.end(),
                         [&](const Vec3& c) { return (x - c).norm() < pass.frozen_radius; });
    };
  // Reach the requested h when coarsening, too: edges under 0.7 h are contracted (the halves
  // of a split edge, over 0.75 h, are not). Measured with 0.5 h before: the 100k sphere asked
  // for 2h ended at 44.6k vertices (CGAL 23.8k), now 20.2k; edges in [0.7 h, 1.4 h] on the
  // torus / ellipsoid / spot 98.5 / 97.6 / 96.3 % -> 99.3 / 99.4 / 99.2 %.
  ao.short_abs = 0.7 * h;
  const fitting::SurfaceFitter* reference =
      kind == fitting::ReconstructionKind::walton ? nullptr : pass.reference;
  // Splits and contractions renumber the vertices: no hints.
  auto oo = stage_optimize_options(options, reference, /*hints=*/false);
  oo.curves = pass.curves;
  oo.expect_intersections = pass.expect_intersections;
  if (pass.guarded) oo.guard_angles_below_deg = kGuardedAngleDeg;
  const fitting::ReconstructionFactory surfaces =
      reference ? fitting::reference_reconstruction(
                      std::shared_ptr<const fitting::SurfaceFitter>(reference, [](const auto*) {}),
                      kind, /*hints=*/false)
                : fitting::reconstruction_factory(kind, placement_fit(kind, options.degree));
  const auto* sizing = pass.sizing;
  // Short feature edges that no contraction can remove: the size grows from their length
  // away from them (ShortFeatureSizing; the contraction threshold, 0.7 h, and half the
  // distance: spot with its seams 24.2 deg; 0.5 h the same, 0.3 h 21.3; a third of the
  // distance 23.5, 0.7 of it 21.0, all of it 15.5).
  const auto short_features = std::make_shared<const adapt::ShortFeatureSizing>(mesh, h, 0.7 * h, 0.5);
  if (!short_features->empty() || sizing)
    ao.sizing = [sizing, short_features](const Vec3& p) {
      const double s = (*short_features)(p);
      return sizing ? std::min((*sizing)(p), s) : s;
    };
  adapt::adapt(mesh, ao, surfaces);
  if (sizing && pass.reference && pass.tolerance > 0 && options.refine == RefineOrder::none) {
    // A posteriori (flat output): split where a triangle is still farther than eps from the
    // surface, with a 10 % margin (the optimization that follows moves the vertices a little).
    // [Curved output has none: splitting every triangle whose 6-node element was over eps
    // made adaptation passes fold and be undone (ellipsoid, eps 1e-3: 8.6 eps).]
    for (int round = 0; round < 3; ++round) {
      const auto over = edges_over_tolerance(mesh, *pass.reference, 0.9 * pass.tolerance);
      if (over.empty()) break;
      adapt::split_edges(mesh, over, *surfaces(mesh));
      mesh.garbage_collection();
    }
  }
  for (int i = 0; i < pass.optimize_steps; ++i)
    if (!optimize::optimize_iteration(mesh, oo).accepted) break;
}

void run_adapt_stage(TriMesh& mesh, StageContext& ctx, double input_mean_edge) {
  if (!adapts(ctx.options)) return;
  // Error-driven sizing: the local target edge from the curvature of the stage input's
  // reconstruction (its own fits when points do not go onto the input's).
  const double tolerance = sizing_tolerance(ctx.options, mesh);
  std::unique_ptr<fitting::SurfaceFitter> sizing_fit;
  std::optional<adapt::SizingField> sizing;
  if (tolerance > 0) {
    const auto* in = ctx.measure.input_fitter;
    const fitting::SurfaceFitter* base = in && in->source_vertices() == mesh.n_vertices() ? in : nullptr;
    if (!base) base = (sizing_fit = std::make_unique<fitting::SurfaceFitter>(mesh, job_fit_options(ctx.options))).get();
    const int order = ctx.options.refine == RefineOrder::none ? 1
                      : ctx.options.refine == RefineOrder::quadratic ? 2 : 3;
    sizing.emplace(*base, adapt::SizingOptions{.tolerance = tolerance,
                                               .order = order,
                                               .min_edge = ctx.options.min_edge,
                                               .max_edge = ctx.options.max_edge,
                                               .gradation = ctx.options.gradation});
  }
  const double h = sizing ? sizing->max_size() : target_edge_length(ctx.options, input_mean_edge);
  // Guard against absurd targets before any work: the vertex count scales as (h0/h)^2.
  // (The prediction can exceed any integer type: it is printed as a double, never cast.)
  const double predicted =
      sizing ? sizing->predicted_vertices()
             : std::pow(input_mean_edge / h, 2.0) * static_cast<double>(mesh.n_vertices());
  if (!(predicted <= 5e7))
    throw LimitExceeded((sizing ? "tolerance: " + num(tolerance) : "target_edge: " + num(h)) +
                        " would make about " + num(predicted) + " vertices (limit 5e7)");
  const int n = ctx.options.optimize_iterations > 0 ? ctx.options.optimize_iterations
                                                    : kDefaultAdaptIterations;
  const double t0 = ctx.elapsed();
  int it = 0;
  // The last iterations only optimize [ours]: an adaptation pass can leave a few poor
  // triangles that one optimization iteration does not repair, and the output should not
  // depend on which iteration happened to be last.
  const int polish = n >= 4 ? 2 : (n >= 2 ? 1 : 0);
  // Points go onto the reconstruction of the stage's input (ReferenceSurface::input), as in
  // the optimize stage: measured on the 100k lat-long sphere adapted to h/2 (5 iterations,
  // d = 2), max |x| - 1 = 7.5e-9 (as adapt() alone) where per-pass reconstructions left
  // 4.2e-6 before; to 2h: 7.5e-9 against 3.6e-7 with surface iteration.
  std::unique_ptr<fitting::SurfaceFitter> own;
  const fitting::SurfaceFitter* reference = stage_reference(mesh, ctx, /*same_vertices=*/false, own);
  auto oo = stage_optimize_options(ctx.options, reference, /*hints=*/false);
  oo.expect_intersections = ctx.input_intersects();
  // Feature vertices slide along the stage input's feature curves.
  const features::FeatureCurves curves(mesh, ctx.options.degree);
  oo.curves = &curves;
  // Guards [ours]: a pass that adds folds, or that makes far more vertices than h asks for,
  // is undone and adaptation stops (the remaining iterations only optimize); the stage
  // returns its best adapted state (fewest folds, then the largest minimum angle). Reported on
  // a 32k-vertex creature with sharp creases: a second pass went 6.3k -> 55.6k vertices with
  // 12,075 folded triangles; measured on suzanne (coarse, 47 sharp "folds"): 507 -> 287k.
  const double max_vertices = 4.0 * std::max(predicted, static_cast<double>(mesh.n_vertices()));
  bool adapting = true;
  BestState best;
  // Quality floor: an adapted state counts only if it keeps the stage input's worst angle and
  // folds and stays within an edge (of h or the input) of the input; when none does, the stage's input is
  // optimized instead (suzanne: 7.2 -> 0.20 deg and vertices over 2 h away, before).
  const IterationMetrics entry = ctx.result.history.back();
  const double dist_cap = std::max(h, input_mean_edge);
  // The floor is capped at 30 deg: coarsening an excellent mesh (an icosphere, 52 deg) must
  // make some triangles worse than it had.
  const double angle_floor = std::min(entry.min_angle_deg, 30.0);
  auto eligible = [&](const IterationMetrics& m) {
    return m.folded <= entry.folded && m.min_angle_deg >= angle_floor &&
           m.dist_to_input_max <= dist_cap;
  };
  TriMesh entry_mesh = mesh;
  // A state counts only if it also covers the input [ours]: every input vertex within dist_cap
  // of it. dist_to_input looks from the output's side, where a cut tip or a lost part does not
  // show (a coarse decimated bunny: input vertices 1.4 edges from a state 0.78 from it). Checked
  // only for a state that would be kept.
  const TriMesh& input = ctx.measure.input_fitter ? ctx.measure.input_fitter->mesh() : entry_mesh;
  auto covers_input = [&](const TriMesh& state) {
    return quality::MeshDistance(state, dist_cap).covers(input);
  };
  bool covered_now = false;  // the mesh as it is has passed covers_input (a pass just kept)
  // The best adapted state without new folds, whatever its angle and distance: when no state
  // passes the floor, it is kept if it beats the optimized input on both (below).
  BestState unfloored;
  auto offer = [&](const IterationMetrics& m, int iteration) {
    const bool would_keep = !best.has() || BestState::score(m) >= BestState::score(best.metrics);
    if (eligible(m) && (!would_keep || covered_now || covers_input(mesh)))
      best.offer(mesh, m, iteration);
    else if (m.folded <= entry.folded) unfloored.offer(mesh, m, iteration);
  };
  // One adaptation and one optimization iteration per outer iteration.
  AdaptPass pass{.h = h,
                       .optimize_steps = 1,
                       .reference = reference,
                       .max_vertices = static_cast<int64_t>(max_vertices),
                       .curves = &curves,
                       .sizing = sizing ? &*sizing : nullptr,
                       .tolerance = tolerance,
                       .expect_intersections = oo.expect_intersections};
  // An attempt of n iterations from the stage's input. When none of its states passes the
  // floor, the stage tries once more with every split and contraction guarded [ours]:
  // suzanne's (47 sharp "folds" by the neighbourhood rule) first pass made 68 and was undone,
  // and the stage fell back to the optimized input (8.9 deg); guarded it keeps an adapted
  // state (14.9 deg; 20.4 with its optimization moves guarded too, kGuardedAngleDeg).
  // Guarding every job instead cost the meshes that pass unguarded (spot-decimated 38.7 ->
  // 35.5 deg, spot with its seams 14.0 -> 12.5, teapot 16.5 -> 14.6; bunny-decimated
  // coarsened until input vertices were 1.7 edges from it) and 18 % more time.
  constexpr int kRedos = 3;
  constexpr double kFrozenEdges = 2;
  constexpr size_t kMaxSpots = 64;  // uncovered input vertices taken per redo (frozen() scans them)
  auto attempt = [&] {
    for (it = 1; it <= n; ++it) {
      ctx.begin_iteration("adapt");
      if (adapting && it <= n - polish) {
        const int64_t folds_before = ctx.result.history.back().folded;
        TriMesh before = mesh;
        adapt_and_optimize(mesh, ctx.options, pass);
        int64_t folds = quality::count_folded(mesh);
        // One bad spot does not cost the whole pass [ours]: the pass is redone from its start
        // with no split or contraction within kFrozenEdges h of its folded triangles, or else
        // of the input vertices it left over dist_cap away (up to kRedos times, the places
        // adding up) before it is undone.
        bool uncovered = false;
        size_t n_folded = 0, n_uncovered = 0;  // the places frozen, for the warning
        for (int redo = 0;; ++redo) {
          if (static_cast<double>(mesh.n_vertices()) > max_vertices) break;
          std::vector<Vec3> spots;
          if (folds > folds_before) {
            const auto folded = quality::folded_faces(mesh);
            for (FaceHandle f : mesh.faces())
              if (folded[static_cast<size_t>(f.idx())]) {
                Vec3 c = Vec3::Zero();
                for (VertexHandle v : mesh.fv_range(f)) c += mesh.point(v) / 3;
                spots.push_back(c);
              }
          } else {
            spots = quality::MeshDistance(mesh, dist_cap).uncovered(input, kMaxSpots);
          }
          uncovered = folds <= folds_before && !spots.empty();
          if (spots.empty() || redo == kRedos) break;
          (folds > folds_before ? n_folded : n_uncovered) += spots.size();
          pass.frozen_at.insert(pass.frozen_at.end(), spots.begin(), spots.end());
          pass.frozen_radius = kFrozenEdges * h;
          mesh = before;
          adapt_and_optimize(mesh, ctx.options, pass);
          folds = quality::count_folded(mesh);
        }
        if (!pass.frozen_at.empty() && folds <= folds_before && !uncovered)
          ctx.result.warnings.push_back(
              "adapt: pass " + std::to_string(it) + " redone without splits or contractions near " +
              std::to_string(n_folded) + " folded triangles and " + std::to_string(n_uncovered) +
              " input vertices it had left over " + num(dist_cap) + " away");
        pass.frozen_at.clear();
        const bool too_many = static_cast<double>(mesh.n_vertices()) > max_vertices;
        covered_now = folds <= folds_before && !too_many && !uncovered;
        if (folds > folds_before || too_many || uncovered) {
          ctx.result.warnings.push_back(
              "adapt: pass " + std::to_string(it) + " undone (" + std::to_string(folds_before) +
              " -> " + std::to_string(folds) + " folded, " + std::to_string(before.n_vertices()) +
              " -> " + std::to_string(mesh.n_vertices()) + " vertices" +
              (uncovered ? ", input vertices over " + num(dist_cap) + " from it" : "") +
              "); the remaining iterations only optimize");
          mesh = std::move(before);
          adapting = false;
          optimize::optimize_iteration(mesh, oo);
        }
      } else {
        optimize::optimize_iteration(mesh, oo);
      }
      offer(ctx.report(mesh, "adapt", it), it);
      covered_now = false;
    }
  };
  attempt();
  if (!best.has() && ctx.iterations_used + n <= ctx.options.max_iterations) {
    ctx.result.warnings.push_back(
        "adapt: no adapted state kept the input's quality; adapting again from the stage's "
        "input with every split and contraction guarded");
    mesh = entry_mesh;
    ctx.record_again(entry, "adapt", 0);
    pass.guarded = true;
    oo.guard_angles_below_deg = kGuardedAngleDeg;
    adapting = true;
    attempt();
  }
  if (best.has()) {
    keep_best(mesh, best, ctx, "adapt", n);
    // Curved output [ours]: the a priori size C_p k^p h^(p+1) <= eps is asymptotic, and coarse
    // elements (h k near 1) miss it (unit ellipsoid 1 : 2.1 : 3.3, quadratic, eps 3e-2: 2.5
    // eps). So the curved elements are made as the refine stage will make them and measured
    // against the input's reconstruction; where one is over 0.9 eps the size field shrinks
    // by (0.9 eps / error)^(1/(p+1)) around it and adaptation runs again (up to
    // kCurvedRounds times; a round that folds or loses the quality floor is undone). Six: with
    // the flips guarded against intersections, three rounds left the ellipsoid 0.3 : 0.63 :
    // 0.99 at 1.15 eps (quadratic, eps 1e-3; sizing_test), six reach 0.98.
    // [Splitting the over-tolerance elements instead made adaptation passes fold.]
    int extra = 0;
    const auto* in = ctx.measure.input_fitter;
    if (sizing && ctx.options.refine != RefineOrder::none && in && adapting) {
      constexpr int kCurvedRounds = 6;
      for (int round = 1; round <= kCurvedRounds; ++round) {
        const auto excess = curved_excess(mesh, ctx, *in, tolerance);
        if (excess.empty()) break;
        sizing->shrink(excess);
        ctx.begin_iteration("adapt");
        const IterationMetrics prev = ctx.result.history.back();
        TriMesh before = mesh;
        adapt_and_optimize(mesh, ctx.options, pass);  // with the shrunk sizing
        optimize::optimize_iteration(mesh, oo);
        ++extra;
        const IterationMetrics& m = ctx.report(mesh, "adapt", n + extra);
        if (!eligible(m) || m.folded > prev.folded) {
          ctx.result.warnings.push_back("adapt: curved-element size check " + std::to_string(round) +
                                        " undone (" + std::to_string(m.folded) + " folded, min angle " +
                                        num(m.min_angle_deg) + " deg)");
          mesh = std::move(before);
          ctx.record_again(prev, "adapt", n + extra);
          break;
        }
      }
    }
    ctx.time_stage("adapt", ctx.elapsed() - t0, n + extra);
    return;
  }
  ctx.time_stage("adapt", ctx.elapsed() - t0, n);
  ctx.result.warnings.push_back(
      "adapt: no adapted state kept the input's quality (min angle " + num(angle_floor) +
      " deg, " + std::to_string(entry.folded) + " folded, within " + num(dist_cap) +
      " of the input); the stage's input is optimized instead");
  mesh = std::move(entry_mesh);
  ctx.record_again(entry, "adapt", n);
  run_optimize_stage(mesh, ctx);
  // The optimized input may be no better: a coarse decimated mesh's adapted states were
  // 1.2-1.5 mean edges from its facets (its sharp tips), at 14-22 deg, where the optimized input
  // ended 1.8 edges away at 2.2 deg (stanford-bunny decimated to 606 vertices). Such a state
  // is kept when it is within 1.5 edges and no farther than the optimized input.
  const IterationMetrics fallback = ctx.result.history.back();
  if (unfloored.has() && unfloored.metrics.folded <= fallback.folded &&
      unfloored.metrics.min_angle_deg > fallback.min_angle_deg &&
      unfloored.metrics.dist_to_input_max <=
          std::min(1.5 * dist_cap, std::max(dist_cap, fallback.dist_to_input_max))) {
    ctx.result.warnings.push_back(
        "adapt: the adapted mesh of iteration " + std::to_string(unfloored.iteration) +
        " is kept after all: it beats the optimized input (min angle " +
        num(unfloored.metrics.min_angle_deg) + " against " + num(fallback.min_angle_deg) +
        " deg, " + num(unfloored.metrics.dist_to_input_max) + " against " +
        num(fallback.dist_to_input_max) + " from the input)");
    mesh = std::move(unfloored.mesh);
    ctx.record_again(unfloored.metrics, "adapt", n);
  }
}

evolve::RemeshHook evolve_remesh_hook(const JobOptions& options, int optimize_steps) {
  return [options, optimize_steps](TriMesh& m, const evolve::RemeshRequest& req) {
    JobOptions jo = options;
    jo.degree = req.degree;
    adapt_and_optimize(m, jo, {.h = req.h, .optimize_steps = optimize_steps});  // the surface moves
  };
}

void run_evolve_stage(TriMesh& mesh, StageContext& ctx) {
  const auto& o = ctx.options;
  if (!(o.evolve_time > 0)) return;
  const double t0 = ctx.elapsed();
  evolve::EvolveOptions eo;
  eo.t_end = o.evolve_time;
  eo.dt = o.evolve_dt;
  eo.fit.degree = std::max(o.degree, 2);
  eo.adapt_every = o.adapt_every;
  // A sphere reference centred at the origin gives the exact solution r(t) = sqrt(r0^2 - 4t).
  if (ctx.measure.reference && o.reference.rfind("sphere", 0) == 0)
    eo.sphere_radius = ctx.measure.reference->closest_point(Vec3(1, 0, 0)).norm();
  if (o.adapt && o.target_edge > 0) eo.h = o.target_edge;
  const evolve::RemeshHook hook = o.adapt ? evolve_remesh_hook(o) : evolve::RemeshHook{};
  // The surface moves: distances to the input and to a static reference are meaningless.
  MeasureContext mc;
  mc.fit = ctx.measure.fit;
  int64_t steps = 0;
  auto on_step = [&](const evolve::StepReport& r, const TriMesh& m) {
    auto im = measure(m, mc, "evolve", static_cast<int>(r.step), ctx.elapsed());
    im.evolve = r.metrics;
    ctx.result.history.push_back(im);
    if (ctx.progress) ctx.progress(im);
    steps = r.step;
  };
  // Time steps count against the job's iteration limit, checked up front when dt is given.
  const int64_t budget = std::max(0, o.max_iterations - ctx.iterations_used);
  eo.max_steps = budget;
  if (!(eo.dt > 0)) {
    // Automatic step: 0.1 h^2 with h the mean edge. The semi-implicit scheme is stable for
    // such steps; h_min (the evolve module's default) makes a lat-long mesh's poles dictate
    // thousands of steps. Raised, with a warning, when the steps would not fit the budget.
    const double h = quality::mean_edge_length(mesh);
    eo.dt = 0.1 * h * h;
    if (budget > 0 && o.evolve_time / eo.dt > 0.9 * static_cast<double>(budget)) {
      const double dt = o.evolve_time / (0.9 * static_cast<double>(budget));
      ctx.result.warnings.push_back("evolve: automatic time step " + num(eo.dt) + " raised to " +
                                    num(dt) + " so that t = " + num(o.evolve_time) +
                                    " fits max_iterations (" + std::to_string(budget) +
                                    " steps left)");
      eo.dt = dt;
    }
  }
  if (o.evolve_time / eo.dt > static_cast<double>(budget))
    throw LimitExceeded("max_iterations: evolve to t = " + num(o.evolve_time) + " with dt = " +
                        num(eo.dt) + " needs " + num(o.evolve_time / eo.dt) +
                        " steps, over the limit of " + std::to_string(budget) +
                        "; pass dt >= " + num(o.evolve_time / std::max<double>(budget, 1)) +
                        " (--dt) or dt = 0 (automatic)");
  evolve::EvolveResult res;
  try {
    res = evolve::evolve(mesh, eo, on_step, ctx.cancel, hook);
  } catch (const LimitExceeded& e) {
    throw LimitExceeded(std::string("max_iterations: ") + e.what());
  }
  ctx.iterations_used += static_cast<int>(steps);
  if (res.dt_halvings > 0)
    ctx.result.warnings.push_back("evolve: time step reduced " + std::to_string(res.dt_halvings) +
                                  " times to " + std::to_string(res.dt_final));
  ctx.time_stage("evolve", ctx.elapsed() - t0, static_cast<int>(steps));
}

void run_refine_stage(TriMesh& mesh, StageContext& ctx) {
  if (ctx.options.refine == RefineOrder::none) return;
  const double t0 = ctx.elapsed();
  const auto surface = refine_reconstruction(mesh, ctx);
  ctx.result.refined = refine::refine_uniform(mesh, *surface, refine_order(ctx.options));
  if (!(ctx.result.refined->min_jacobian > 0))
    ctx.result.warnings.push_back("refine: non-positive element Jacobian (min scaled " +
                                  std::to_string(ctx.result.refined->min_jacobian) + ")");
  // The curved elements' geometric error: a "refine" record with the faceted distances of
  // the curved elements (points inside them) in place of the flat triangles'.
  if (ctx.measure.reference || ctx.measure.faceted) {
    IterationMetrics m = ctx.result.history.back();
    const auto& ho = *ctx.result.refined;
    double ref_err = 0, est = 0;
    for (int e = 0; e < static_cast<int>(ho.elements.size()); ++e)
      for (const Vec3& l : face_samples(Vec3(1, 0, 0), Vec3(0, 1, 0), Vec3(0, 0, 1))) {
        const Vec3 x = refine::evaluate_element(ho, e, l).x;
        if (ctx.measure.reference)
          ref_err = std::max(ref_err, (x - ctx.measure.reference->closest_point(x)).norm());
        if (ctx.measure.faceted && ctx.measure.input_fitter)
          est = std::max(est, (x - ctx.measure.input_fitter->project_global(x)).norm());
      }
    if (m.ref) m.ref->ref_faceted_dist_max = ref_err;
    if (ctx.measure.faceted) m.faceted_dist_max = est;
    ctx.record_again(m, "refine", 1);
  }
  ctx.time_stage("refine", ctx.elapsed() - t0, 1);
}

}  // namespace remesh::pipeline

// The job pipeline: stages, per-iteration metrics, progress, cancellation, refusals.
#include "core/pipeline/pipeline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"
#include "core/util/errors.h"

namespace remesh::pipeline {
namespace {

TriMesh sphere_latlong() {
  return shapes::latlong_mesh(*shapes::parse_reference("sphere:r=1"), 16, 16);
}

TEST(Pipeline, ProgressPerIterationWithSaneMetrics) {
  std::vector<IterationMetrics> seen;
  JobOptions o;
  o.optimize_iterations = 4;
  o.reference = "sphere:r=1";
  const auto r = run_pipeline(sphere_latlong(), o, [&](const IterationMetrics& m) { seen.push_back(m); });
  ASSERT_GE(seen.size(), 2u);
  EXPECT_EQ(seen.front().stage, "input");
  EXPECT_EQ(seen.size(), r.history.size());
  const double min0 = seen.front().min_angle_deg;
  for (size_t i = 0; i < seen.size(); ++i) {
    const auto& m = seen[i];
    std::printf("%s\n", to_json(m).c_str());
    EXPECT_EQ(m.vertices, seen.front().vertices);
    EXPECT_GT(m.min_angle_deg, 0);
    EXPECT_LT(m.max_angle_deg, 180);
    EXPECT_GE(m.energy, 2.0 * static_cast<double>(m.faces));
    EXPECT_EQ(m.folded, 0);
    ASSERT_TRUE(m.ref.has_value());
    EXPECT_LT(m.ref->ref_dist_max, 5e-3);
    EXPECT_LT(m.ref->ref_normal_err_max, 0.2);
    EXPECT_LT(m.dist_to_input_max, 5e-3);
    if (i > 0) {
      EXPECT_NE(m.stage, "input");
      EXPECT_GE(m.elapsed_s, seen[i - 1].elapsed_s);
      EXPECT_FALSE(m.self_intersections.has_value()) << "only the input and summary records";
    }
  }
  EXPECT_EQ(seen.front().self_intersections, std::optional<int64_t>(0));
  EXPECT_EQ(r.summary.self_intersections, std::optional<int64_t>(0));
  EXPECT_GT(seen.back().min_angle_deg, min0);  // the optimization did something
  EXPECT_EQ(r.summary.stage, "summary");
  EXPECT_FALSE(r.timings.empty());
  std::printf("%s\n", to_json(r.summary, "ok", r.timings).c_str());
}

// A fold-free input with pole slivers (under 5 deg) starts the untangle stage on its own; with
// nothing to untangle it must stop at once (one iteration here: the first made a fold) and hand
// on a fold-free mesh at least as good as its input.
TEST(Pipeline, UntangleOnAFoldFreeInputStopsWhenItStopsHelping) {
  const TriMesh mesh = shapes::latlong_mesh(*shapes::parse_reference("sphere:r=1"), 120, 120);
  JobOptions o;
  o.optimize_iterations = 1;
  const auto r = run_pipeline(mesh, o);
  const IterationMetrics& in = r.history.front();
  ASSERT_EQ(in.folded, 0);
  ASSERT_LT(in.min_angle_deg, 5.0);
  int untangle_iterations = -1;
  for (const auto& t : r.timings)
    if (t.stage == "untangle") untangle_iterations = t.iterations;
  ASSERT_GE(untangle_iterations, 1) << "the stage should have started (angles under 5 deg)";
  EXPECT_LE(untangle_iterations, 3);
  // What the stage hands on (its last record) has no fold and keeps the input's worst angle.
  const IterationMetrics* last_untangle = nullptr;
  for (const auto& m : r.history)
    if (m.stage == "untangle") last_untangle = &m;
  ASSERT_NE(last_untangle, nullptr);
  EXPECT_EQ(last_untangle->folded, 0);
  EXPECT_GE(last_untangle->min_angle_deg, in.min_angle_deg - 1e-9);
  EXPECT_EQ(r.summary.folded, 0);
}

TEST(Pipeline, InputMetricsOnlyReportAccuracy) {
  JobOptions o;
  o.reference = "sphere:r=1";
  o.degree = 3;
  const auto r = run_pipeline(shapes::icosphere(3), o);
  ASSERT_EQ(r.history.size(), 1u);
  ASSERT_TRUE(r.summary.ref.has_value());
  EXPECT_LT(r.summary.ref->ref_dist_max, 1e-12);
  EXPECT_GT(r.summary.ref->ref_normal_err_max, 0);
  EXPECT_LT(r.summary.ref->ref_normal_err_max, 1e-2);
  EXPECT_LT(r.summary.dist_to_input_max, 1e-12);
}

TEST(Pipeline, CancellationStopsWithinOneIteration) {
  CancelToken token;
  int calls = 0;
  JobOptions o;
  o.optimize_iterations = 20;
  EXPECT_THROW(run_pipeline(sphere_latlong(), o,
                            [&](const IterationMetrics& m) {
                              ++calls;
                              if (m.stage == "optimize" && m.iteration == 2) token.cancel();
                            },
                            &token),
               Cancelled);
  EXPECT_LE(calls, 3 + 1);  // input + 2 optimize (+ at most one more)
  CancelToken pre;
  pre.cancel();
  EXPECT_THROW(run_pipeline(sphere_latlong(), o, {}, &pre), Cancelled);
}

TEST(Pipeline, RefusesNonManifoldInput) {
  // Two fans sharing only vertex 0: a non-manifold ("bow-tie") vertex.
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  std::vector<std::array<int, 3>> f = {{0, 1, 2}, {0, 3, 4}};
  TriMesh m = mesh_from_arrays(p, f);
  JobOptions o;
  o.optimize_iterations = 1;
  o.repair = false;  // --repair off; by default the vertex is split (RepairsByDefault)
  try {
    run_pipeline(m, o);
    FAIL() << "non-manifold mesh accepted";
  } catch (const TopologyError& e) {
    std::printf("refused: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("non-manifold"), std::string::npos);
  }
}

TEST(Pipeline, WaltonBaselineAndIterationLimit) {
  // The Walton–Meek baseline places points on G1 quartic patches: far closer to the sphere
  // than the faceted mesh (linear). (Its lack of convergence order shows under refinement,
  // tests/adapt/table1_test.cpp; on one coarse mesh it can beat a degree-2 WALF.)
  double dist[3];
  const Projection methods[3] = {Projection::linear, Projection::walton, Projection::walf};
  for (int i = 0; i < 3; ++i) {
    JobOptions o;
    o.optimize_iterations = 2;
    o.projection = methods[i];
    o.reference = "sphere:r=1";
    const auto r = run_pipeline(sphere_latlong(), o);
    EXPECT_EQ(r.summary.folded, 0);
    dist[i] = r.summary.ref->ref_dist_max;
  }
  std::printf("ref_dist_max linear %.2e walton %.2e walf %.2e\n", dist[0], dist[1], dist[2]);
  EXPECT_LT(dist[1], 0.1 * dist[0]);
  EXPECT_LT(dist[2], 0.1 * dist[0]);
  JobOptions lim;
  lim.optimize_iterations = 3;
  lim.max_iterations = 3;
  lim.untangle = true;  // untangle iterations count against the limit too
  EXPECT_THROW(run_pipeline(sphere_latlong(), lim), LimitExceeded);
}

TEST(Pipeline, ProjectionsNoneAndLinearRun) {
  for (auto p : {Projection::none, Projection::linear}) {
    JobOptions o;
    // 3 iterations: after 2 the unprojected mesh's min angle (16.9 deg) is still under the
    // input's (19.6), and the stage keeps its best state, the input.
    o.optimize_iterations = 3;
    o.projection = p;
    const auto r = run_pipeline(sphere_latlong(), o);
    EXPECT_EQ(r.summary.folded, 0);
    EXPECT_LT(r.summary.valence_max, r.history.front().valence_max);  // poles flipped away
    EXPECT_EQ(r.summary.vertices, r.history.front().vertices);
  }
}

// ReferenceSurface (docs/ALGORITHMS.md §2.4): projecting onto the reconstruction of the job's
// input keeps the vertices at the input reconstruction's accuracy, where the per-iteration
// reconstruction (the paper's) accumulates the errors of fits on the intermediate meshes. A
// lat-long sphere with valence-128 poles: its first iterations bunch the poles' vertices.
// Runs `o` (5 iterations at d = 3 against the unit sphere) with `surface`; checks no folds and
// a better minimum angle; returns the final metrics.
IterationMetrics run_on_surface(JobOptions o, ReferenceSurface surface) {
  const auto mesh = shapes::latlong_mesh(*shapes::parse_reference("sphere:r=1"), 64, 128);
  o.optimize_iterations = 5;
  o.degree = 3;
  o.surface = surface;
  o.reference = "sphere:r=1";
  const auto r = run_pipeline(mesh, o);
  const auto& in = r.history.front();
  const auto& out = r.history.back();
  std::printf("%s, surface %s: %lld -> %lld vertices, ref_dist_max %.3e, min angle %.2f -> %.2f\n",
              o.adapt ? "adapt" : "optimize", std::string(surface_name(surface)).c_str(),
              static_cast<long long>(in.vertices), static_cast<long long>(out.vertices),
              out.ref->ref_dist_max, in.min_angle_deg, out.min_angle_deg);
  EXPECT_EQ(out.folded, 0);
  EXPECT_GT(out.min_angle_deg, std::max(in.min_angle_deg, o.adapt ? 25.0 : 0.0));
  return out;
}

TEST(Pipeline, InputSurfaceDoesNotAccumulateProjectionErrors) {
  const auto fixed = run_on_surface({}, ReferenceSurface::input);
  const auto per_iteration = run_on_surface({}, ReferenceSurface::iteration);
  // measured: 3.6e-7 against 1.3e-4
  EXPECT_LT(fixed.ref->ref_dist_max, 0.05 * per_iteration.ref->ref_dist_max);
}

// The same for the adapt stage (coarsening to twice the mean edge), whose points are located
// spatially on the input's reconstruction since splits and contractions renumber vertices.
TEST(Pipeline, InputSurfaceKeepsAdaptationAtTheInputReconstructionsAccuracy) {
  JobOptions o;
  o.adapt = true;
  o.target_edge_rel = 2;
  const auto fixed = run_on_surface(o, ReferenceSurface::input);
  const auto per_iteration = run_on_surface(o, ReferenceSurface::iteration);
  EXPECT_LT(fixed.vertices, 4000);  // from 8066
  // measured: 9.2e-7 against 1.2e-5
  EXPECT_LT(fixed.ref->ref_dist_max, 0.2 * per_iteration.ref->ref_dist_max);
}

}  // namespace
}  // namespace remesh::pipeline

// Mean-curvature flow (docs/ALGORITHMS.md §11.3-11.5): sphere convergence, stability under a too
// large dt, options validation, cancellation, callbacks and the remesh-hook schedule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/evolve/mcf.h"
#include "core/shapes/generators.h"
#include "core/util/errors.h"
#include "tests/evolve/evolve_test_util.h"

namespace remesh::evolve {
namespace {

double min_edge(const TriMesh& mesh) {
  double m = 1e300;
  for (auto e : mesh.edges()) m = std::min(m, mesh.calc_edge_length(e));
  return m;
}

struct SphereRun {
  double h = 0, err = 0;
  int64_t steps = 0;
  double seconds = 0;
};

// Sphere r0 = 1 to t = 0.1 with dt = c h_min^2; error max_i | |x_i| - sqrt(1 - 4t) |.
SphereRun run_sphere(int level, int d, double c) {
  TriMesh mesh = shapes::icosphere(level, 1.0);
  EvolveOptions o;
  o.t_end = 0.1;
  o.fit.degree = d;
  o.dt_factor = c;
  o.sphere_radius = 1.0;
  SphereRun r;
  r.h = testing::mean_edge(mesh);
  const EvolveResult res = evolve(mesh, o);
  r.err = *res.final_metrics.radius_err;
  r.steps = res.steps;
  r.seconds = res.seconds_total;
  EXPECT_NEAR(res.t, 0.1, 1e-12);
  EXPECT_EQ(res.dt_halvings, 0);
  EXPECT_EQ(res.fallback_rows, 0);
  return r;
}

TEST(MeanCurvatureFlow, SphereConvergence) {
  // Levels 1..4 (42..2562 vertices). The automatic dt = 0.1 h_min^2 makes the finest level
  // too expensive for a unit test; dt = c h_min^2 keeps the O(h^2) time error (measured:
  // see the printed table).
  const int level_lo = 1, level_hi = 4;
  const double c = 0.5;
  for (int d = 2; d <= 4; ++d) {
    std::vector<double> h, err;
    std::printf("  d=%d:", d);
    for (int level = level_lo; level <= level_hi; ++level) {
      const SphereRun r = run_sphere(level, d, c);
      h.push_back(r.h);
      err.push_back(r.err);
      std::printf("  L%d %.3e (%lld steps, %.1fs)", level, r.err, static_cast<long long>(r.steps),
                  r.seconds);
    }
    const auto ord = testing::orders(h, err);
    std::printf("\n     orders:");
    for (double x : ord) std::printf(" %.2f", x);
    std::printf("\n");
    const double predicted = std::min(d - 1, 2);
    EXPECT_GE(ord.back(), predicted - 0.3) << "d=" << d;
  }
}

TEST(MeanCurvatureFlow, ShrinkingSphereMetricsAndCallback) {
  TriMesh mesh = shapes::icosphere(2, 1.0);
  EvolveOptions o;
  o.t_end = 0.05;
  o.dt = 0.005;
  o.sphere_radius = 1.0;
  std::vector<double> times, volumes;
  const EvolveResult res = evolve(mesh, o, [&](const StepReport& rep, const TriMesh& m) {
    EXPECT_EQ(static_cast<size_t>(m.n_vertices()), 162u);
    times.push_back(rep.metrics.time);
    volumes.push_back(rep.metrics.volume);
    ASSERT_TRUE(rep.metrics.radius_err.has_value());
    EXPECT_LT(*rep.metrics.radius_err, 0.02);
    EXPECT_GT(rep.metrics.min_edge, 0);
  });
  EXPECT_EQ(res.steps, 10);
  ASSERT_EQ(times.size(), 10u);
  EXPECT_NEAR(times.back(), 0.05, 1e-14);
  for (size_t k = 1; k < volumes.size(); ++k) EXPECT_LT(volumes[k], volumes[k - 1]);
  // Volume of the sphere of radius sqrt(1 - 4t) (the faceted volume is a bit smaller).
  const double r = std::sqrt(1 - 4 * 0.05);
  EXPECT_NEAR(volumes.back(), 4.0 / 3.0 * M_PI * r * r * r, 0.15);
  EXPECT_NEAR(res.final_metrics.time, 0.05, 1e-14);
}

TEST(MeanCurvatureFlow, TooLargeStepNeverGivesNaN) {
  // dt far beyond 0.1 h^2 (and beyond the extinction time 0.25 as a whole run).
  for (double dt : {0.02, 0.1, 0.2}) {
    TriMesh mesh = shapes::icosphere(2, 1.0);
    EvolveOptions o;
    o.t_end = 0.2;
    o.dt = dt;
    o.sphere_radius = 1.0;
    try {
      const EvolveResult res = evolve(mesh, o);
      std::printf("  dt=%.3f: %lld steps, %d halvings, radius_err %.3e\n", dt,
                  static_cast<long long>(res.steps), res.dt_halvings, *res.final_metrics.radius_err);
      EXPECT_NEAR(res.t, 0.2, 1e-12);
      // The per-step volume guard (50 %) halves dt = 0.2 automatically.
      if (dt >= 0.2) {
        EXPECT_GE(res.dt_halvings, 1);
      }
      EXPECT_LT(*res.final_metrics.radius_err, 0.3);
    } catch (const SolverError& e) {
      std::printf("  dt=%.3f: SolverError: %s\n", dt, e.what());
    }
    for (auto v : mesh.vertices()) ASSERT_TRUE(mesh.point(v).allFinite());
  }
}

TEST(MeanCurvatureFlow, FlowThroughExtinctionIsAClearError) {
  // The unit sphere vanishes at t = 0.25; asking for t = 0.3 must fail cleanly.
  TriMesh mesh = shapes::icosphere(2, 1.0);
  EvolveOptions o;
  o.t_end = 0.3;
  o.dt = 0.01;
  o.max_dt_halvings = 6;
  EXPECT_THROW(evolve(mesh, o), SolverError);
  for (auto v : mesh.vertices()) ASSERT_TRUE(mesh.point(v).allFinite());
}

TEST(MeanCurvatureFlow, ValidatesOptions) {
  TriMesh mesh = shapes::icosphere(1, 1.0);
  EvolveOptions o;
  o.t_end = 0.01;
  auto expect_bad = [&](EvolveOptions x) { EXPECT_THROW(evolve(mesh, x), InvalidInput); };
  EvolveOptions x = o;
  x.fit.degree = 1;
  expect_bad(x);
  x = o;
  x.dt = -1;
  expect_bad(x);
  x = o;
  x.t_end = std::nan("");
  expect_bad(x);
  x = o;
  x.adapt_every = -2;
  expect_bad(x);
  // t_end = 0: nothing happens.
  x = o;
  x.t_end = 0;
  const EvolveResult res = evolve(mesh, x);
  EXPECT_EQ(res.steps, 0);
}

TEST(MeanCurvatureFlow, CancelAndHookSchedule) {
  TriMesh mesh = shapes::icosphere(2, 1.0);
  EvolveOptions o;
  o.t_end = 0.02;
  o.dt = 0.002;
  o.adapt_every = 3;
  o.trigger_min_angle_deg = 0;
  o.trigger_long = 0;
  o.trigger_short = 0;
  std::vector<int64_t> hook_steps;
  const EvolveResult res = evolve(mesh, o, {}, nullptr, [&](TriMesh&, const RemeshRequest& r) {
    hook_steps.push_back(r.step);
    EXPECT_EQ(r.reason, "schedule");
    EXPECT_GT(r.h, 0);
  });
  EXPECT_EQ(res.steps, 10);
  EXPECT_EQ(hook_steps, (std::vector<int64_t>{3, 6, 9}));
  EXPECT_EQ(res.remesh_calls, 3);

  CancelToken token;
  int calls = 0;
  TriMesh mesh2 = shapes::icosphere(2, 1.0);
  EXPECT_THROW(evolve(mesh2, o, [&](const StepReport&, const TriMesh&) {
                 if (++calls == 2) token.cancel();
               }, &token),
               Cancelled);
  EXPECT_EQ(calls, 2);
  EXPECT_GT(min_edge(mesh2), 0);
}

}  // namespace
}  // namespace remesh::evolve

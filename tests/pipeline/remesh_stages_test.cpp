// Pipeline stages that change the vertex set or the elements: adapt, evolve, refine.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/mesh/attributes.h"
#include "core/pipeline/pipeline.h"
#include "core/pipeline/stages.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "core/shapes/implicit_surface.h"
#include "core/util/errors.h"

namespace remesh::pipeline {
namespace {

int euler(const TriMesh& m) {
  return static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) +
         static_cast<int>(m.n_faces());
}

TEST(AdaptStage, RefinesTowardsTheTargetAndKeepsTheSurface) {
  const auto torus = shapes::parse_reference("torus:R=1,r=0.3");
  TriMesh mesh = shapes::marching_mesh(*torus, 0.2);
  const int chi = euler(mesh);
  const double h = 0.06;
  JobOptions o;
  o.adapt = true;
  o.target_edge = h;
  o.optimize_iterations = 3;
  o.degree = 3;
  o.reference = torus->spec();
  int adapt_reports = 0;
  const auto r = run_pipeline(mesh, o, [&](const IterationMetrics& m) {
    if (m.stage == "adapt") ++adapt_reports;
  });
  EXPECT_EQ(adapt_reports, 3);
  EXPECT_EQ(euler(r.mesh), chi);
  EXPECT_EQ(quality::count_folded(r.mesh), 0);
  int in_band = 0;
  for (auto e : r.mesh.edges()) {
    const double l = r.mesh.calc_edge_length(e);
    in_band += l >= 0.7 * h && l <= 1.4 * h;
  }
  const double frac = static_cast<double>(in_band) / static_cast<double>(r.mesh.n_edges());
  std::printf("adapt torus: %zu -> %zu vertices, %.1f%% edges in [0.7h,1.4h], min angle %.1f, "
              "ref_dist_max %.2e\n",
              mesh.n_vertices(), r.mesh.n_vertices(), 100 * frac, r.summary.min_angle_deg,
              r.summary.ref->ref_dist_max);
  EXPECT_GE(frac, 0.9);
  EXPECT_GE(r.summary.min_angle_deg, 25);
  // The same job placing points on the faceted mesh: its error is the input's chord error,
  // which the high-order placement must beat by a wide margin.
  o.projection = Projection::linear;
  const auto lin = run_pipeline(mesh, o);
  std::printf("ref_dist_max: walf %.2e, linear %.2e\n", r.summary.ref->ref_dist_max,
              lin.summary.ref->ref_dist_max);
  EXPECT_LT(r.summary.ref->ref_dist_max, 0.25 * lin.summary.ref->ref_dist_max);
}

TEST(AdaptStage, CoarsensAGoodMeshTowardsALargerTarget) {
  // A uniform icosphere asked for twice its edge length: the paper's contraction criteria
  // alone leave a good mesh as it is; the stage's absolute-shortness rule must coarsen it
  // (about 4x fewer vertices at the target) and keep it on the sphere.
  const TriMesh mesh = shapes::icosphere(5);
  const double h0 = quality::mean_edge_length(mesh);
  JobOptions o;
  o.adapt = true;
  o.target_edge = 2 * h0;
  o.optimize_iterations = 5;
  o.degree = 3;
  o.reference = "sphere:r=1";
  const auto r = run_pipeline(mesh, o);
  const double h1 = quality::mean_edge_length(r.mesh);
  std::printf("coarsen icosphere: %zu -> %zu vertices, mean edge %.4f -> %.4f (target %.4f), "
              "angles %.1f..%.1f, ref_dist_max %.2e\n",
              mesh.n_vertices(), r.mesh.n_vertices(), h0, h1, 2 * h0, r.summary.min_angle_deg,
              r.summary.max_angle_deg, r.summary.ref->ref_dist_max);
  EXPECT_LT(r.mesh.n_vertices(), mesh.n_vertices() / 2);
  EXPECT_GT(h1, 1.4 * h0);
  EXPECT_EQ(euler(r.mesh), 2);
  EXPECT_EQ(quality::count_folded(r.mesh), 0);
  EXPECT_GE(r.summary.min_angle_deg, 25);
  EXPECT_LT(r.summary.ref->ref_dist_max, 1e-4);
}

TEST(AdaptStage, RefusesTargetsThatExplodeTheMesh) {
  JobOptions o;
  o.adapt = true;
  o.target_edge = 1e-6;
  EXPECT_THROW(run_pipeline(shapes::icosphere(2), o), LimitExceeded);
  o.target_edge = 0.1;
  o.projection = Projection::none;
  EXPECT_THROW(run_pipeline(shapes::icosphere(2), o), InvalidInput);
}

TEST(EvolveStage, SphereShrinksAsTheExactSolution) {
  JobOptions o;
  o.evolve_time = 0.05;
  o.degree = 2;
  o.reference = "sphere:r=1";
  int steps = 0;
  double last_err = -1;
  const auto r = run_pipeline(shapes::icosphere(3), o, [&](const IterationMetrics& m) {
    if (m.stage != "evolve") return;
    ++steps;
    ASSERT_TRUE(m.evolve.has_value());
    ASSERT_TRUE(m.evolve->radius_err.has_value());
    last_err = *m.evolve->radius_err;
  });
  EXPECT_GT(steps, 5);
  const double r_exact = std::sqrt(1 - 4 * 0.05);
  double rmax = 0;
  for (auto v : r.mesh.vertices()) rmax = std::max(rmax, r.mesh.point(v).norm());
  std::printf("evolve: %d steps, radius error %.3e, max |x| %.6f (exact %.6f)\n", steps, last_err,
              rmax, r_exact);
  EXPECT_LT(last_err, 0.02);
  EXPECT_NEAR(rmax, r_exact, 0.02);
}

TEST(EvolveStage, DefaultStepOnTheLatLongSphere) {
  // `--evolve 0.1` on the 40x40 lat-long unit sphere with every default: the automatic step
  // (0.1 h_mean^2) fits the default 1000-iteration limit. With 0.1 h_min^2 the poles' short
  // edges asked for more than 1000 steps and the job was refused.
  JobOptions o;
  o.evolve_time = 0.1;
  o.reference = "sphere:r=1";
  const TriMesh mesh = shapes::latlong_mesh(*shapes::parse_reference("sphere:r=1"), 40, 40);
  int steps = 0;
  double last_err = -1, t = 0;
  const auto r = run_pipeline(mesh, o, [&](const IterationMetrics& m) {
    if (m.stage != "evolve") return;
    ++steps;
    t = m.evolve->time;
    last_err = m.evolve->radius_err.value_or(-1);
  });
  std::printf("lat-long evolve to 0.1: %d steps, radius error %.3e\n", steps, last_err);
  EXPECT_NEAR(t, 0.1, 1e-9);
  EXPECT_LE(steps, o.max_iterations);
  EXPECT_GT(steps, 20);
  EXPECT_LT(last_err, 0.02);
  // An explicit step that does not fit is refused with what to pass instead.
  o.evolve_dt = 1e-5;
  try {
    run_pipeline(mesh, o);
    ADD_FAILURE() << "10000 steps accepted";
  } catch (const LimitExceeded& e) {
    EXPECT_NE(std::string(e.what()).find("pass dt >= 0.0001"), std::string::npos) << e.what();
  }
}

TEST(RefineStage, QuadraticAndCubicElementsOnTheSurface) {
  for (auto order : {RefineOrder::quadratic, RefineOrder::cubic}) {
    JobOptions o;
    o.refine = order;
    o.degree = 4;
    const auto r = run_pipeline(shapes::icosphere(2), o);
    ASSERT_TRUE(r.refined.has_value());
    const int nodes_per_element = order == RefineOrder::quadratic ? 6 : 10;
    EXPECT_EQ(r.refined->elements.size(), r.mesh.n_faces());
    for (const auto& e : r.refined->elements) ASSERT_EQ(static_cast<int>(e.size()), nodes_per_element);
    EXPECT_GT(r.refined->min_jacobian, 0);
    double worst = 0;
    for (const auto& p : r.refined->nodes) worst = std::max(worst, std::abs(p.norm() - 1));
    EXPECT_LT(worst, 2e-4);  // nodes on the degree-4 WALF of a level-2 icosphere
  }
}

TEST(StageNames, AreTheStagesJobsRun) {
  // stage_names() (what the server's GetServerInfo lists) names every stage a job can run,
  // and only those: the union of the records' and timings' stages over jobs that turn each
  // stage on, less "input" and "summary".
  std::set<std::string> seen;
  auto run = [&](const JobOptions& o, bool coloured = false) {
    TriMesh mesh = shapes::icosphere(2);
    if (coloured) {
      VertexFields f;
      f.color = true;
      f.values.assign(mesh.n_vertices() * 4, 0.5);
      set_vertex_fields(mesh, f);
    }
    const auto r = run_pipeline(std::move(mesh), o);
    for (const auto& m : r.history) seen.insert(m.stage);
    for (const auto& t : r.timings) seen.insert(t.stage);
  };
  JobOptions untangle_optimize;
  untangle_optimize.untangle = true;
  untangle_optimize.optimize_iterations = 1;
  run(untangle_optimize);
  JobOptions adapt;
  adapt.adapt = true;
  adapt.target_edge_rel = 1;
  adapt.optimize_iterations = 1;
  run(adapt, true);  // and the attributes' transfer
  JobOptions evolve;
  evolve.evolve_time = 0.01;
  run(evolve);
  JobOptions refine;
  refine.refine = RefineOrder::quadratic;
  run(refine);
  seen.erase("input");
  seen.erase("summary");
  const auto& names = stage_names();
  EXPECT_EQ(seen, std::set<std::string>(names.begin(), names.end()));
  EXPECT_EQ(names.size(), seen.size()) << "a stage is listed twice";
}

}  // namespace
}  // namespace remesh::pipeline

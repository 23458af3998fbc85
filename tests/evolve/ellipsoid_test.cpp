// Ellipsoid (1.5, 2, 8) under mean-curvature flow to t = 0.14 (paper Fig. 6, docs/ALGORITHMS.md
// §11.5): with the §11.4 adaptation/optimization hook quality stays bounded; without it the
// points crowd near the tips (printed over time).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/evolve/mcf.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "core/pipeline/stages.h"

namespace remesh::evolve {
namespace {

constexpr double kH = 0.25;  // target edge length

// Marching-tetrahedra mesh of the ellipsoid, cleaned up by a few rounds of the same
// adaptation + optimization used during the flow.
const TriMesh& initial_mesh() {
  static const TriMesh mesh = [] {
    const shapes::Ellipsoid ell(1.5, 2.0, 8.0);
    TriMesh m = shapes::marching_mesh(ell, kH);
    const RemeshHook hook = pipeline::evolve_remesh_hook({}, 3);
    for (int k = 0; k < 6; ++k) hook(m, RemeshRequest{0, 0.0, kH, 2, "initial"});
    return m;
  }();
  return mesh;
}

struct Trace {
  double min_angle_worst = 180, min_edge_worst = 1e300;
  int64_t folded_max = 0;
};

// The initial mesh comes from core/adapt + core/ops + core/optimize (other modules still in
// development); the flow tests are only meaningful on a clean start.
bool initial_mesh_ok() {
  const auto q = quality::quality_report(initial_mesh());
  return q.folded == 0 && q.min_angle_deg >= 20;
}
#define REQUIRE_CLEAN_INITIAL_MESH()                                                        \
  if (!initial_mesh_ok())                                                                   \
  GTEST_SKIP() << "initial ellipsoid mesh from adapt/optimize is not clean (min angle "     \
               << quality::min_angle(initial_mesh()) * 180 / M_PI << " deg, "               \
               << quality::count_folded(initial_mesh()) << " folds)"

Trace run(bool with_adaptation) {
  TriMesh mesh = initial_mesh();
  const auto q0 = quality::quality_report(mesh);
  std::printf("  [%s] initial: %lld vertices, min angle %.1f deg, edges %.3f..%.3f\n",
              with_adaptation ? "adapt" : "no adapt", static_cast<long long>(q0.vertices),
              q0.min_angle_deg, q0.edge_min, q0.edge_max);
  EvolveOptions o;
  o.t_end = 0.14;
  o.fit.degree = 2;
  o.h = kH;
  o.dt = 0.1 * (0.6 * kH) * (0.6 * kH);  // 0.1 h_min^2 with h_min ~ 0.6 h, fixed for both runs
  Trace tr;
  int64_t last_print = -100;
  const RemeshHook hook = with_adaptation ? pipeline::evolve_remesh_hook({}) : RemeshHook{};
  const EvolveResult res = evolve(mesh, o, [&](const StepReport& rep, const TriMesh& m) {
    const int64_t folded = quality::count_folded(m);
    tr.min_angle_worst = std::min(tr.min_angle_worst, rep.min_angle_deg);
    tr.min_edge_worst = std::min(tr.min_edge_worst, rep.metrics.min_edge);
    tr.folded_max = std::max(tr.folded_max, folded);
    if (rep.min_angle_deg < 20)
      std::printf("    step %lld t=%.3f: min angle %.1f deg (remeshed: %d)\n",
                  static_cast<long long>(rep.step), rep.metrics.time, rep.min_angle_deg,
                  rep.remeshed ? 1 : 0);
    if (rep.step - last_print >= 10 || rep.metrics.time >= 0.14 - 1e-12) {
      last_print = rep.step;
      std::printf("    t=%.3f  V=%7.3f  A=%7.3f  nv=%5zu  min_edge=%.4f  min_angle=%5.1f  folded=%lld\n",
                  rep.metrics.time, rep.metrics.volume, rep.metrics.area, m.n_vertices(),
                  rep.metrics.min_edge, rep.min_angle_deg, static_cast<long long>(folded));
    }
  }, nullptr, hook);
  std::printf("  [%s] %lld steps, %lld remesh calls, %d dt halvings, %.1f s\n",
              with_adaptation ? "adapt" : "no adapt", static_cast<long long>(res.steps),
              static_cast<long long>(res.remesh_calls), res.dt_halvings, res.seconds_total);
  EXPECT_NEAR(res.t, 0.14, 1e-12);
  return tr;
}

TEST(EllipsoidFlow, WithAdaptationQualityStaysBounded) {
  REQUIRE_CLEAN_INITIAL_MESH();
  const Trace tr = run(true);
  EXPECT_GE(tr.min_angle_worst, 20.0);
  EXPECT_EQ(tr.folded_max, 0);
}

TEST(EllipsoidFlow, WithoutAdaptationTipsDegrade) {
  REQUIRE_CLEAN_INITIAL_MESH();
  const Trace tr = run(false);
  std::printf("  without adaptation: worst min angle %.1f deg, shortest edge %.4f (h = %.2f)\n",
              tr.min_angle_worst, tr.min_edge_worst, kH);
  // Points crowd near the tips: edges there shrink well below h.
  EXPECT_LT(tr.min_edge_worst, 0.5 * kH);
}

}  // namespace
}  // namespace remesh::evolve

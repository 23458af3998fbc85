// Error-driven sizing (core/adapt/sizing.h) through run_pipeline with the CLI's defaults
// (`--tolerance EPS`, which implies the adapt stage, 5 iterations): an ellipsoid whose
// semi-axes are in ratio 1 : 2.1 : 3.3 (curvature from 0.09 to 11), from a fine lat-long
// mesh. Asserted: the output's triangles (points inside them, not only the vertices) are
// within 1.1 eps of the exact surface, no folds, min angle >= 30 deg, the vertex count grows
// as eps^-1 (within 15 %), and a uniform mesh that meets the same eps (its h found by
// bisection, each step a uniform adapt run) needs at least twice the vertices. Also the size
// near short feature edges that no contraction removes (adapt::ShortFeatureSizing).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/adapt/sizing.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh::pipeline {
namespace {

const char* kSpec = "ellipsoid:a=0.3,b=0.63,c=0.99";

const TriMesh& input() {
  static const TriMesh m = shapes::latlong_mesh(shapes::Ellipsoid(0.3, 0.63, 0.99), 80, 160);
  return m;
}

JobResult run(const JobOptions& o) { return run_pipeline(input(), o); }

JobOptions sized(double eps) {
  JobOptions o;
  o.tolerance = eps;
  o.reference = kSpec;
  return o;
}

TEST(Sizing, MeetsTheToleranceWithFewerVerticesThanUniform) {
  std::vector<double> eps_list{1e-2, 3e-3, 1e-3}, counts;
  for (double eps : eps_list) {
    const auto r = run(sized(eps));
    const auto& s = r.summary;
    ASSERT_TRUE(s.ref.has_value());
    std::printf("eps %.0e: V %lld, triangles to the ellipsoid %.3e (%.2f eps), estimate %.3e, "
                "vertices %.2e, min angle %.2f, max %.2f, folded %lld\n",
                eps, static_cast<long long>(s.vertices), s.ref->ref_faceted_dist_max,
                s.ref->ref_faceted_dist_max / eps, s.faceted_dist_max.value_or(-1),
                s.ref->ref_dist_max, s.min_angle_deg, s.max_angle_deg,
                static_cast<long long>(s.folded));
    EXPECT_LE(s.ref->ref_faceted_dist_max, 1.1 * eps);
    EXPECT_EQ(s.folded, 0);
    EXPECT_GE(s.min_angle_deg, 30.0);
    counts.push_back(static_cast<double>(s.vertices));
  }
  const double slope = std::log(counts.back() / counts.front()) / std::log(eps_list.back() / eps_list.front());
  std::printf("vertex count ~ eps^%.3f\n", slope);
  EXPECT_NEAR(slope, -1.0, 0.15);

  // The uniform mesh for eps = 1e-2: the largest target edge whose adapted mesh meets it
  // (bisection on log h, each step `--adapt --target-edge H`).
  const double eps = eps_list.front();
  JobOptions u;
  u.adapt = true;
  u.reference = kSpec;
  double lo = 0.005, hi = 0.08;  // meets / misses eps
  int64_t v_lo = 0;
  for (int step = 0; step < 6; ++step) {
    const double h = std::sqrt(lo * hi);
    u.target_edge = h;
    const auto r = run(u);
    const bool meets = r.summary.ref->ref_faceted_dist_max <= eps;
    std::printf("uniform h %.4f: V %lld, triangles to the ellipsoid %.3e%s\n", h,
                static_cast<long long>(r.summary.vertices), r.summary.ref->ref_faceted_dist_max,
                meets ? " (meets eps)" : "");
    if (meets) {
      lo = h;
      v_lo = r.summary.vertices;
    } else {
      hi = h;
    }
  }
  ASSERT_GT(v_lo, 0) << "no uniform h in the bracket meets eps";
  std::printf("eps %.0e: sized %.0f vertices, uniform %lld (h %.4f): ratio %.2f\n", eps,
              counts.front(), static_cast<long long>(v_lo), lo, static_cast<double>(v_lo) / counts.front());
  EXPECT_LE(2 * counts.front(), static_cast<double>(v_lo));
}

TEST(Sizing, CurvedElementsNeedFewerVertices) {
  // `--tolerance 1e-3 --refine quadratic|cubic`: the curved elements (points inside them) are
  // within eps (measured 0.98 and 0.89; 1.05 and 0.89 before the curved size check, which
  // shrinks the size field where an element is over 0.9 eps and adapts again) with positive
  // Jacobians, on over 10x fewer vertices than flat triangles need.
  const double eps = 1e-3;
  const auto linear = run(sized(eps));
  for (RefineOrder order : {RefineOrder::quadratic, RefineOrder::cubic}) {
    JobOptions o = sized(eps);
    o.refine = order;
    const auto r = run(o);
    ASSERT_TRUE(r.refined.has_value());
    const auto& m = r.history.back();  // the refine record: the curved elements' errors
    ASSERT_EQ(m.stage, "refine");
    std::printf("%s, eps %.0e: V %lld (flat triangles: %lld), curved elements to the ellipsoid "
                "%.3e (%.2f eps), estimate %.3e, min scaled Jacobian %.3f\n",
                order == RefineOrder::quadratic ? "quadratic" : "cubic", eps,
                static_cast<long long>(m.vertices), static_cast<long long>(linear.summary.vertices),
                m.ref->ref_faceted_dist_max, m.ref->ref_faceted_dist_max / eps,
                m.faceted_dist_max.value_or(-1), r.refined->min_jacobian);
    EXPECT_LE(m.ref->ref_faceted_dist_max, eps);
    EXPECT_GT(r.refined->min_jacobian, 0);
    EXPECT_LE(10 * m.vertices, linear.summary.vertices);
  }
}

}  // namespace
}  // namespace remesh::pipeline

namespace remesh::adapt {
namespace {

// ShortFeatureSizing: a short feature edge whose two ends stay (here curve ends, then a crease
// corner) sets the size to its length at its midpoint, growing by half the distance, up to h;
// an end that may slide along its curve, a long edge or no feature leave h everywhere.
TEST(ShortFeatureSizing, GrowsFromTheEdgesNoContractionRemoves) {
  TriMesh mesh = shapes::icosphere(3);
  const EdgeHandle e0(0);
  const HalfedgeHandle h0 = mesh.halfedge_handle(e0, 0);
  const VertexHandle a = mesh.from_vertex_handle(h0), b = mesh.to_vertex_handle(h0);
  const double len = mesh.calc_edge_length(e0), h = 4 * len;
  const Vec3 mid = 0.5 * (mesh.point(a) + mesh.point(b));
  EXPECT_TRUE(ShortFeatureSizing(mesh, h, 0.7 * h, 0.5).empty()) << "no feature edge";

  mesh.status(e0).set_feature(true);  // an isolated piece: both ends are curve ends
  {
    const ShortFeatureSizing s(mesh, h, 0.7 * h, 0.5);
    ASSERT_EQ(s.size(), 1u);
    EXPECT_DOUBLE_EQ(s(mid), len);
    for (VertexHandle v : mesh.vertices()) {
      const double d = (mesh.point(v) - mid).norm();
      EXPECT_NEAR(s(mesh.point(v)), std::min(h, len + 0.5 * d), 1e-12);
    }
    EXPECT_DOUBLE_EQ(s(-mid), h);  // the far side of the sphere
    EXPECT_TRUE(ShortFeatureSizing(mesh, h, 0.9 * len, 0.5).empty()) << "not short";
  }
  // The curve goes on through b: b may slide along it, so a contraction can remove e0.
  HalfedgeHandle next;
  for (HalfedgeHandle g : mesh.voh_range(b))
    if (mesh.to_vertex_handle(g) != a) next = g;
  mesh.status(mesh.edge_handle(next)).set_feature(true);
  EXPECT_TRUE(ShortFeatureSizing(mesh, h, 0.7 * h, 0.5).empty());
  mesh.status(b).set_feature(true);  // b a crease corner: both edges stay
  EXPECT_EQ(ShortFeatureSizing(mesh, h, 0.7 * h, 0.5).size(), 2u);
}

}  // namespace
}  // namespace remesh::adapt

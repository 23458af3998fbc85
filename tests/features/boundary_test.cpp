// Open boundaries in the optimize stage (core/features: boundary edges are feature edges), through run_pipeline
// with the CLI's defaults (`--optimize 5`): a spherical cap whose boundary circle carries
// irregularly spaced vertices. Boundary vertices slide along the cubic reconstruction of the
// input's boundary polyline: they stay on the circle to O(h^4) (asserted: observed order >= 3
// over three resolutions), the boundary spacing evens out and the worst angle improves. The
// adapt stage refines the boundary with split points on the boundary curve.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/mesh/validate.h"
#include "core/features/feature_curves.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"

namespace remesh::features {
namespace {

constexpr double kThetaMax = 1.0;  // cap of the unit sphere, polar angle <= 1 rad

/// Rings of the unit sphere at polar angles j * kThetaMax / m; ring spacing ~ h; the boundary
/// ring's azimuths perturbed by up to 35 % of their spacing (still ordered).
TriMesh cap(double h) {
  const int m = std::max(2, static_cast<int>(std::lround(kThetaMax / h)));
  std::vector<Vec3> pts;
  std::vector<std::vector<int>> ring_ids;
  std::vector<std::vector<double>> ring_phi;
  pts.push_back(Vec3(0, 0, 1));
  ring_ids.push_back({0});
  ring_phi.push_back({0});
  for (int j = 1; j <= m; ++j) {
    const double th = j * kThetaMax / m;
    const int n = std::max(6, static_cast<int>(std::lround(2 * M_PI * std::sin(th) / h)));
    std::vector<int> ids;
    std::vector<double> phis;
    for (int k = 0; k < n; ++k) {
      double phi = 2 * M_PI * k / n + (j % 2) * M_PI / n;
      if (j == m) phi += 0.35 * (2 * M_PI / n) * std::sin(2.7 * k);
      ids.push_back(static_cast<int>(pts.size()));
      phis.push_back(phi);
      pts.push_back(Vec3(std::sin(th) * std::cos(phi), std::sin(th) * std::sin(phi), std::cos(th)));
    }
    ring_ids.push_back(ids);
    ring_phi.push_back(phis);
  }
  std::vector<std::array<int, 3>> faces;
  const auto& r1 = ring_ids[1];
  for (size_t k = 0; k < r1.size(); ++k) faces.push_back({0, r1[k], r1[(k + 1) % r1.size()]});
  for (size_t j = 1; j + 1 < ring_ids.size(); ++j) {
    const auto &A = ring_ids[j], &B = ring_ids[j + 1];
    const auto &a = ring_phi[j], &b = ring_phi[j + 1];
    const size_t na = A.size(), nb = B.size();
    auto phi_a = [&](size_t i) { return a[i % na] + (i >= na ? 2 * M_PI : 0); };
    auto phi_b = [&](size_t k) { return b[k % nb] + (k >= nb ? 2 * M_PI : 0); };
    size_t i = 0, k = 0;
    while (i < na || k < nb) {
      if (i < na && (k >= nb || phi_a(i + 1) < phi_b(k + 1))) {
        faces.push_back({A[i % na], B[k % nb], A[(i + 1) % na]});
        ++i;
      } else {
        faces.push_back({A[i % na], B[k % nb], B[(k + 1) % nb]});
        ++k;
      }
    }
  }
  return mesh_from_arrays(pts, faces);
}

struct Boundary {
  double circle_err = 0;    ///< max distance of boundary vertices to the exact circle
  double spacing_ratio = 0; ///< longest / shortest boundary edge
};

Boundary measure_boundary(const TriMesh& m) {
  Boundary b;
  const double z = std::cos(kThetaMax), r = std::sin(kThetaMax);
  double lmin = 1e300, lmax = 0;
  for (auto v : m.vertices()) {
    if (!m.is_boundary(v)) continue;
    const Vec3 p = m.point(v);
    b.circle_err = std::max(b.circle_err, std::hypot(std::hypot(p.x(), p.y()) - r, p.z() - z));
  }
  for (auto e : m.edges()) {
    if (!m.is_boundary(e)) continue;
    const double l = m.calc_edge_length(e);
    lmin = std::min(lmin, l);
    lmax = std::max(lmax, l);
  }
  b.spacing_ratio = lmax / lmin;
  return b;
}

TEST(BoundarySlide, CurveEvaluationInterpolatesAndIsFourthOrder) {
  double prev = 0;
  for (double h : {0.1, 0.05, 0.025}) {
    const TriMesh m = cap(h);
    const FeatureCurves c(m);
    ASSERT_EQ(c.size(), 1u);
    ASSERT_TRUE(c.closed(0));
    // Through the points, and between them on the circle to O(h^4).
    double at_points = 0, between = 0;
    const double z = std::cos(kThetaMax), r = std::sin(kThetaMax);
    for (auto v : m.vertices()) {
      if (!m.is_boundary(v)) continue;
      const auto p = c.locate(m.point(v));
      ASSERT_EQ(p.chain, 0);
      at_points = std::max(at_points, (c.evaluate(p.chain, p.s) - m.point(v)).norm());
      const Vec3 q = c.evaluate(p.chain, p.s + 0.5 * h);
      between = std::max(between, std::hypot(std::hypot(q.x(), q.y()) - r, q.z() - z));
    }
    EXPECT_LT(at_points, 1e-12);
    std::printf("h %.3f: curve error between points %.3e%s\n", h, between,
                prev > 0 ? (" order " + std::to_string(std::log2(prev / between))).c_str() : "");
    if (prev > 0) {
      EXPECT_GT(std::log2(prev / between), 3.5);
    }
    prev = between;
  }
}

TEST(BoundarySlide, OptimizeStageSlidesBoundaryVerticesAtHighOrder) {
  double prev = 0;
  for (double h : {0.1, 0.05, 0.025}) {
    const TriMesh in = cap(h);
    const Boundary b0 = measure_boundary(in);
    pipeline::JobOptions o;  // the CLI's defaults with --optimize 5
    o.optimize_iterations = 5;
    const auto r = pipeline::run_pipeline(in, o);
    const Boundary b = measure_boundary(r.mesh);
    std::printf("h %.3f: V %zu, boundary on the circle %.3e, spacing ratio %.2f -> %.2f, "
                "min angle %.2f -> %.2f%s\n",
                h, in.n_vertices(), b.circle_err, b0.spacing_ratio, b.spacing_ratio,
                r.history.front().min_angle_deg, r.summary.min_angle_deg,
                prev > 0 ? (", order " + std::to_string(std::log2(prev / b.circle_err))).c_str() : "");
    EXPECT_TRUE(validate(r.mesh).ok());
    EXPECT_LT(b.spacing_ratio, 0.8 * b0.spacing_ratio);  // the boundary vertices moved
    EXPECT_GE(r.summary.min_angle_deg, r.history.front().min_angle_deg);
    EXPECT_LT(b.circle_err, 0.05 * h * h);  // far below the chord error of a faceted boundary
    if (prev > 0) {
      EXPECT_GT(std::log2(prev / b.circle_err), 3.0);
    }
    prev = b.circle_err;
  }
}

TEST(BoundarySlide, AdaptStageSplitsBoundaryEdgesOnTheCurve) {
  // `--optimize 5 --adapt --target-edge H/2`: the boundary is refined too (its edges split at
  // the midpoint of the boundary curve's cubic, short ones contracted), and the boundary
  // vertices stay on the circle at high order; a point of the surface at the chord midpoint
  // would be O(h^2) off it.
  double prev = 0;
  for (double h : {0.1, 0.05, 0.025}) {
    const TriMesh in = cap(h);
    size_t nb0 = 0, nb = 0;
    for (auto e : in.edges()) nb0 += in.is_boundary(e);
    pipeline::JobOptions o;
    o.optimize_iterations = 5;
    o.adapt = true;
    o.target_edge = 0.5 * quality::mean_edge_length(in);
    const auto r = pipeline::run_pipeline(in, o);
    size_t in_range = 0;
    for (auto e : r.mesh.edges()) {
      if (!r.mesh.is_boundary(e)) continue;
      ++nb;
      const double l = r.mesh.calc_edge_length(e);
      in_range += l >= 0.7 * o.target_edge && l <= 1.4 * o.target_edge;
    }
    const Boundary b = measure_boundary(r.mesh);
    const double fraction = static_cast<double>(in_range) / static_cast<double>(nb);
    std::printf("h %.3f: adapt to h/2: V %zu -> %zu, boundary edges %zu -> %zu (%.1f %% in "
                "[0.7, 1.4] target), on the circle %.3e, min angle %.2f%s\n",
                h, in.n_vertices(), r.mesh.n_vertices(), nb0, nb, 100 * fraction, b.circle_err,
                r.summary.min_angle_deg,
                prev > 0 ? (", order " + std::to_string(std::log2(prev / b.circle_err))).c_str() : "");
    EXPECT_TRUE(validate(r.mesh).ok());
    EXPECT_GT(nb, 3 * nb0 / 2);  // the boundary was refined
    EXPECT_GE(fraction, 0.95);   // to the target length
    EXPECT_GE(r.summary.min_angle_deg, 30.0);
    EXPECT_LT(b.circle_err, 0.05 * h * h);
    if (prev > 0) {
      EXPECT_GT(std::log2(prev / b.circle_err), 3.0);
    }
    prev = b.circle_err;
  }
}

}  // namespace
}  // namespace remesh::features

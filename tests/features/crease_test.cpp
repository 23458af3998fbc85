// Creases at high order, through run_pipeline with the CLI's defaults (feature angle 60 deg):
// irregular meshes of a flat-capped cylinder (two circular 90-degree creases), adapted to the
// input's h with optimization. Crease vertices stay on the exact crease circles to
// O(h^(d+1)) (asserted: observed order >= d + 1 - 0.5 for d = 2, 3), the mesh still covers the
// exact creases (within 2x the input's chord error), and triangles stay well shaped.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "core/features/features.h"
#include "core/mesh/validate.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/feature_shapes.h"
#include "tests/support/mesh_distance.h"

namespace remesh::features {
namespace {

struct CreaseStats {
  double vertex_err = 0;   // max distance of a feature vertex to the exact creases
  double surface_err = 0;  // max distance of any vertex to the exact surface
  double coverage = 0;     // max distance of exact crease points to the mesh
  int64_t feature_vertices = 0;
};

CreaseStats crease_stats(const TriMesh& m, const shapes::CappedCylinder& s) {
  CreaseStats c;
  std::vector<FaceHandle> near;
  for (VertexHandle v : m.vertices()) {
    c.surface_err = std::max(c.surface_err, (m.point(v) - s.closest_point(m.point(v))).norm());
    if (!on_feature(m, v)) continue;
    ++c.feature_vertices;
    c.vertex_err = std::max(c.vertex_err, *s.feature_distance(m.point(v)));
    for (FaceHandle f : m.vf_range(v)) near.push_back(f);
  }
  for (double z : {-s.half_length(), s.half_length()})
    for (int i = 0; i < 1000; ++i) {
      const double phi = 2 * M_PI * (i + 0.5) / 1000;
      const Vec3 p(s.radius() * std::cos(phi), s.radius() * std::sin(phi), z);
      double d = INFINITY;
      for (FaceHandle f : near) {
        auto it = m.cfv_iter(f);
        const Vec3 a = m.point(*it), b = m.point(*++it), cc = m.point(*++it);
        d = std::min(d, (p - test_support::closest_on_triangle(p, a, b, cc)).norm());
      }
      c.coverage = std::max(c.coverage, d);
    }
  return c;
}

class CreaseConvergence : public ::testing::TestWithParam<int> {};

TEST_P(CreaseConvergence, CreaseVerticesConvergeAtHighOrder) {
  const int d = GetParam();
  const shapes::CappedCylinder shape(1.0, 1.0);
  double prev = 0, prev_h = 0;
  for (double h : {0.2, 0.1, 0.05}) {
    const TriMesh in = shapes::capped_cylinder_mesh(shape, h, 0.5, 7);
    TriMesh marked = in;
    mark_features(marked, {});
    const CreaseStats s0 = crease_stats(marked, shape);
    pipeline::JobOptions o;  // the CLI's defaults with --optimize 5 --adapt --target-edge H
    o.optimize_iterations = 5;
    o.adapt = true;
    o.target_edge = h;
    o.degree = d;
    const auto r = pipeline::run_pipeline(in, o);
    ASSERT_TRUE(validate(r.mesh).ok());
    const CreaseStats s = crease_stats(r.mesh, shape);
    const double min_angle = quality::min_angle(r.mesh) * 180 / M_PI;
    std::printf("d %d h %.3f: V %zu -> %zu, feature vertices %lld, crease vertex error %.3e, "
                "surface %.3e, crease coverage %.3e (input %.3e), min angle %.2f -> %.2f, "
                "folded %lld%s\n",
                d, h, in.n_vertices(), r.mesh.n_vertices(), static_cast<long long>(s.feature_vertices),
                s.vertex_err, s.surface_err, s.coverage, s0.coverage,
                quality::min_angle(in) * 180 / M_PI, min_angle,
                static_cast<long long>(quality::count_folded(r.mesh)),
                prev > 0 ? (", order " + std::to_string(std::log(prev / s.vertex_err) /
                                                        std::log(prev_h / h))).c_str()
                         : "");
    EXPECT_EQ(quality::count_folded(r.mesh), 0);
    EXPECT_LE(s.coverage, 2 * s0.coverage);
    EXPECT_GE(min_angle, 30.0);
    if (prev > 0) {
      EXPECT_GE(std::log(prev / s.vertex_err) / std::log(prev_h / h), d + 0.5);
    }
    prev = s.vertex_err;
    prev_h = h;
  }
}

INSTANTIATE_TEST_SUITE_P(Degrees, CreaseConvergence, ::testing::Values(2, 3));

}  // namespace
}  // namespace remesh::features

// Attributes through the job pipeline (core/fitting/field_transfer.h, docs/ALGORITHMS.md §2.5):
// per-vertex colours, UVs and normals of the input are carried to the output of run_pipeline
// with the CLI's defaults. Convergence: smooth fields on a torus, remeshed with
// `--optimize 5 --adapt --target-edge-rel 1` at three sizes, for d = 2 and 3; the error at the
// output vertices (against the exact field at their closest torus point) must fall at order
// >= d + 0.5 in the mean edge (RMS; the maximum at >= d - 0.25). Unmoved vertices keep their values bit for bit; `attributes drop`
// gives positions only; repair's welding keeps each value on its position.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/mesh/attributes.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh::pipeline {
namespace {

constexpr double kR = 1.0, kr = 0.3;

// The exact fields at the torus point with the angles of x (for a torus around z, the closest
// point of x has x's angle around the axis and x's angle around the tube).
void exact_fields(const Vec3& x, double* r) {
  const double th = std::atan2(x.y(), x.x());
  const double rho = std::hypot(x.x(), x.y());
  const double ph = std::atan2(x.z(), rho - kR);
  r[0] = 0.5 + 0.3 * std::sin(th) * std::cos(ph);   // red
  r[1] = 0.5 + 0.3 * std::cos(2 * th + ph);         // green
  r[2] = 0.5 + 0.2 * std::sin(3 * ph);              // blue
  r[3] = 1.0;                                       // alpha
  r[4] = std::cos(th) * (1 + 0.2 * std::sin(ph));   // u
  r[5] = std::sin(th + ph);                         // v
  const Vec3 n = Vec3(std::cos(ph) * std::cos(th), std::cos(ph) * std::sin(th), std::sin(ph));
  for (int i = 0; i < 3; ++i) r[6 + i] = n[i];      // normal
}

TriMesh with_fields(TriMesh mesh) {
  VertexFields f;
  f.color = f.uv = f.normal = true;
  f.values.resize(mesh.n_vertices() * 9);
  for (auto v : mesh.vertices()) exact_fields(mesh.point(v), f.row(static_cast<size_t>(v.idx())));
  set_vertex_fields(mesh, f);
  return mesh;
}

struct Errors {
  double h = 0, color = 0, uv = 0, normal_deg = 0;
  double color_rms = 0, uv_rms = 0;
};

Errors remesh_and_measure(double spacing, int degree) {
  JobOptions o;  // the CLI's defaults, and --optimize 5 --adapt --target-edge-rel 1 --degree d
  o.optimize_iterations = 5;
  o.adapt = true;
  o.target_edge_rel = 1;
  o.degree = degree;
  const auto r =
      run_pipeline(with_fields(shapes::marching_mesh(shapes::Torus(kR, kr), spacing)), o);
  const VertexFields f = vertex_fields(r.mesh);
  EXPECT_TRUE(f.color && f.uv && f.normal);
  EXPECT_EQ(f.size(), r.mesh.n_vertices());
  Errors e;
  e.h = quality::mean_edge_length(r.mesh);
  double want[9];
  for (auto v : r.mesh.vertices()) {
    exact_fields(r.mesh.point(v), want);
    const double* got = f.row(static_cast<size_t>(v.idx()));
    for (int c = 0; c < 4; ++c) e.color = std::max(e.color, std::abs(got[c] - want[c]));
    for (int c = 4; c < 6; ++c) e.uv = std::max(e.uv, std::abs(got[c] - want[c]));
    for (int c = 0; c < 4; ++c) e.color_rms += (got[c] - want[c]) * (got[c] - want[c]);
    for (int c = 4; c < 6; ++c) e.uv_rms += (got[c] - want[c]) * (got[c] - want[c]);
    const Vec3 n(got[6], got[7], got[8]), m(want[6], want[7], want[8]);
    EXPECT_NEAR(n.norm(), 1.0, 1e-12);
    e.normal_deg = std::max(e.normal_deg, std::acos(std::clamp(n.dot(m), -1.0, 1.0)) * 180 / M_PI);
  }
  e.color_rms = std::sqrt(e.color_rms / (3.0 * static_cast<double>(r.mesh.n_vertices())));
  e.uv_rms = std::sqrt(e.uv_rms / (2.0 * static_cast<double>(r.mesh.n_vertices())));
  return e;
}

double order(double e0, double e1, double h0, double h1) { return std::log(e0 / e1) / std::log(h0 / h1); }

// Measured (this build): d = 2: RMS orders colour 3.10 3.11, uv 3.46 3.25; max over the whole
// range colour 2.52, uv 2.86, normal 2.55. d = 3: RMS colour 3.65 3.87, uv 3.92 3.94; max
// colour 3.04, uv 3.77, normal 3.61. The maximum is set by a few vertices (10-25x the RMS),
// so its order is asserted over the whole range and with a quarter order of slack.
void expect_convergence(int degree) {
  std::vector<Errors> runs;
  for (double spacing : {0.12, 0.06, 0.03}) runs.push_back(remesh_and_measure(spacing, degree));
  for (size_t i = 0; i < runs.size(); ++i)
    std::printf("d=%d h=%.4f  colour %.3e (rms %.3e)  uv %.3e (rms %.3e)  normal %.3e deg\n",
                degree, runs[i].h, runs[i].color, runs[i].color_rms, runs[i].uv, runs[i].uv_rms,
                runs[i].normal_deg);
  for (size_t i = 1; i < runs.size(); ++i) {
    const auto &a = runs[i - 1], &b = runs[i];
    const double oc = order(a.color_rms, b.color_rms, a.h, b.h);
    const double ou = order(a.uv_rms, b.uv_rms, a.h, b.h);
    std::printf("d=%d RMS orders: colour %.2f  uv %.2f\n", degree, oc, ou);
    EXPECT_GE(oc, degree + 0.5) << "colour RMS, step " << i;
    EXPECT_GE(ou, degree + 0.5) << "uv RMS, step " << i;
  }
  const auto &a = runs.front(), &b = runs.back();
  const double oc = order(a.color, b.color, a.h, b.h), ou = order(a.uv, b.uv, a.h, b.h),
               on = order(a.normal_deg, b.normal_deg, a.h, b.h);
  std::printf("d=%d max orders over the range: colour %.2f  uv %.2f  normal %.2f\n", degree, oc,
              ou, on);
  EXPECT_GE(oc, degree - 0.25) << "colour max";
  EXPECT_GE(ou, degree - 0.25) << "uv max";
  EXPECT_GE(on, degree - 0.25) << "normal max";
}

TEST(AttributeTransfer, SmoothFieldsOnATorusConvergeAtTheOrderOfTheFitDegree2) {
  expect_convergence(2);
}
TEST(AttributeTransfer, SmoothFieldsOnATorusConvergeAtTheOrderOfTheFitDegree3) {
  expect_convergence(3);
}

TEST(AttributeTransfer, UnmovedVerticesKeepTheirValuesBitForBit) {
  const TriMesh in = with_fields(shapes::marching_mesh(shapes::Torus(kR, kr), 0.12));
  const auto r = run_pipeline(in, JobOptions{});  // no stage moves a vertex
  const VertexFields a = vertex_fields(in), b = vertex_fields(r.mesh);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.values, b.values);
}

TEST(AttributeTransfer, DropGivesPositionsOnly) {
  JobOptions o;
  o.optimize_iterations = 1;
  o.keep_attributes = false;
  const auto r = run_pipeline(with_fields(shapes::icosphere(2)), o);
  EXPECT_FALSE(has_vertex_fields(r.mesh));
}

TEST(AttributeTransfer, RepairWeldingKeepsEachValueOnItsPosition) {
  // Two triangles of a square that do not share their diagonal's vertices: repair welds them.
  const std::vector<Vec3> p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  TriMesh mesh = mesh_from_arrays(p, {{0, 1, 2}, {3, 4, 5}});
  VertexFields f;
  f.color = true;
  for (const auto& q : p) f.values.insert(f.values.end(), {q.x(), q.y(), 0.25, 1.0});
  set_vertex_fields(mesh, f);
  const auto r = run_pipeline(std::move(mesh), JobOptions{});
  ASSERT_EQ(r.mesh.n_vertices(), 4u);
  const VertexFields out = vertex_fields(r.mesh);
  ASSERT_TRUE(out.color);
  for (auto v : r.mesh.vertices()) {
    const double* c = out.row(static_cast<size_t>(v.idx()));
    EXPECT_EQ(c[0], static_cast<double>(static_cast<float>(r.mesh.point(v).x())));
    EXPECT_EQ(c[1], static_cast<double>(static_cast<float>(r.mesh.point(v).y())));
    EXPECT_EQ(c[2], 0.25);
  }
}

}  // namespace
}  // namespace remesh::pipeline

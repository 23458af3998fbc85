// Attributes through the job pipeline (core/fitting/field_transfer.h, docs/ALGORITHMS.md §2.5):
// per-vertex colours, UVs and normals of the input are carried to the output of run_pipeline
// with the CLI's defaults. Convergence: smooth fields on a torus, remeshed with
// `--optimize 5 --adapt --target-edge-rel 1` at three sizes, for d = 2 and 3; the error at the
// output vertices (against the exact field at their closest torus point) must fall at order
// >= d + 0.5 in the mean edge (RMS; the maximum at >= d - 0.25). Unmoved vertices keep their values bit for bit; `attributes drop`
// gives positions only; repair's welding keeps each value on its position. UVs with seams (per
// corner, a torus with its two seam loops) converge the same way, and no output triangle is
// inverted in UV space or spans a seam; face groups keep their border as a feature line.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <set>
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

// A parametric torus grid with the corner UVs (theta / 2 pi, phi / 2 pi): two seam loops
// (u = 0 | 1 and v = 0 | 1), where the corners of the faces on either side differ.
TriMesh torus_with_seams(int nu, int nv) {
  std::vector<Vec3> p;
  std::vector<std::array<int, 3>> f;
  std::vector<std::array<Eigen::Vector2d, 3>> uv;
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double a = 2 * M_PI * i / nu, b = 2 * M_PI * j / nv;
      p.emplace_back((kR + kr * std::cos(b)) * std::cos(a), (kR + kr * std::cos(b)) * std::sin(a),
                     kr * std::sin(b));
    }
  auto id = [&](int i, int j) { return (i % nu) * nv + (j % nv); };
  auto t = [&](int i, int j) { return Eigen::Vector2d(double(i) / nu, double(j) / nv); };
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      uv.push_back({t(i, j), t(i + 1, j), t(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      uv.push_back({t(i, j), t(i + 1, j + 1), t(i, j + 1)});
    }
  TriMesh m = mesh_from_arrays(p, f);
  set_corner_uvs(m, uv);
  return m;
}

double uv_area(const std::array<Eigen::Vector2d, 3>& t) {
  const Eigen::Vector2d a = t[1] - t[0], b = t[2] - t[0];
  return 0.5 * (a.x() * b.y() - a.y() * b.x());
}

struct SeamErrors {
  double h = 0, max = 0, rms = 0;
};

SeamErrors remesh_torus_with_seams(int nu, int nv, int degree) {
  JobOptions o;
  o.optimize_iterations = 5;
  o.adapt = true;
  o.target_edge_rel = 1;
  o.degree = degree;
  const TriMesh in = torus_with_seams(nu, nv);
  const auto r = run_pipeline(in, o);
  const auto uvs = corner_uvs(r.mesh);
  // Most output vertices are new or moved (the test measures the transfer, not a copy).
  std::set<std::array<double, 3>> at_input;
  for (auto v : in.vertices()) at_input.insert({in.point(v).x(), in.point(v).y(), in.point(v).z()});
  int64_t moved = 0;
  for (auto v : r.mesh.vertices())
    moved += !at_input.count({r.mesh.point(v).x(), r.mesh.point(v).y(), r.mesh.point(v).z()});
  EXPECT_GT(moved, static_cast<int64_t>(r.mesh.n_vertices() * 9 / 10));
  EXPECT_EQ(uvs.size(), r.mesh.n_faces());
  SeamErrors e;
  e.h = quality::mean_edge_length(r.mesh);
  int64_t inverted = 0, spanning = 0, n = 0;
  for (auto f : r.mesh.faces()) {
    const auto& t = uvs[static_cast<size_t>(f.idx())];
    if (!(uv_area(t) > 0)) ++inverted;  // the input's UV triangles all have positive area
    for (int i = 1; i < 3; ++i)
      if ((t[i] - t[0]).cwiseAbs().maxCoeff() > 0.25) ++spanning;  // across a seam
    int i = 0;
    for (auto v : r.mesh.fv_range(f)) {
      const Vec3 x = r.mesh.point(v);
      const double th = std::atan2(x.y(), x.x()), ph = std::atan2(x.z(), std::hypot(x.x(), x.y()) - kR);
      const Eigen::Vector2d want(th / (2 * M_PI), ph / (2 * M_PI));
      Eigen::Vector2d d = t[static_cast<size_t>(i++)] - want;
      for (int c = 0; c < 2; ++c) d[c] -= std::round(d[c]);  // the seam side: 0 or 1
      e.max = std::max(e.max, d.cwiseAbs().maxCoeff());
      e.rms += d.squaredNorm();
      n += 2;
    }
  }
  e.rms = std::sqrt(e.rms / static_cast<double>(n));
  EXPECT_EQ(inverted, 0) << "UV triangles inverted";
  EXPECT_EQ(spanning, 0) << "output triangles whose UVs span a seam";
  return e;
}

// Measured (this build): d = 2: RMS orders 3.28, 3.53, max over the range 3.65; d = 3: RMS
// 8.41, 5.72, max 6.32 (the regular grid's symmetry helps). More than 90 % of the output's
// vertices are new or moved; none of its UV triangles is inverted or spans a seam.
void expect_seam_convergence(int degree) {
  std::vector<SeamErrors> runs;
  for (int nv : {10, 20, 40}) runs.push_back(remesh_torus_with_seams(nv * 3, nv, degree));
  for (const auto& r : runs)
    std::printf("seams d=%d h=%.4f  uv max %.3e  rms %.3e\n", degree, r.h, r.max, r.rms);
  for (size_t i = 1; i < runs.size(); ++i) {
    const double o = order(runs[i - 1].rms, runs[i].rms, runs[i - 1].h, runs[i].h);
    std::printf("seams d=%d RMS order %.2f\n", degree, o);
    EXPECT_GE(o, degree + 0.5) << "step " << i;
  }
  const double o = order(runs.front().max, runs.back().max, runs.front().h, runs.back().h);
  std::printf("seams d=%d max order over the range %.2f\n", degree, o);
  EXPECT_GE(o, degree - 0.25);
}

TEST(AttributeTransfer, UvsWithSeamsOnATorusConvergeAndNoTriangleSpansASeamDegree2) {
  expect_seam_convergence(2);
}
TEST(AttributeTransfer, UvsWithSeamsOnATorusConvergeAndNoTriangleSpansASeamDegree3) {
  expect_seam_convergence(3);
}

TEST(AttributeTransfer, FaceGroupsKeepTheirBorderAsAFeatureLine) {
  // Two groups on an icosphere: z > 0 and z <= 0 by face centroid (a zigzag border).
  TriMesh m = shapes::icosphere(3);
  std::vector<int> g(m.n_faces());
  for (auto f : m.faces()) {
    Vec3 c = Vec3::Zero();
    for (auto v : m.fv_range(f)) c += m.point(v);
    g[static_cast<size_t>(f.idx())] = c.z() > 0 ? 1 : 0;
  }
  set_face_groups(m, g);
  auto lib = std::make_shared<MaterialLibrary>();
  lib->names = {"south", "north"};
  set_material_library(m, lib);
  const auto border_in = attribute_border_edges(m);
  JobOptions o;
  o.optimize_iterations = 5;
  o.adapt = true;
  o.target_edge_rel = 0.7;
  const auto r = run_pipeline(std::move(m), o);
  ASSERT_TRUE(has_face_groups(r.mesh));
  ASSERT_EQ(material_library(r.mesh), lib);
  const auto go = face_groups(r.mesh);
  EXPECT_EQ(std::count(go.begin(), go.end(), 0) + std::count(go.begin(), go.end(), 1),
            static_cast<long>(go.size()));
  // The border is kept: it is as long as before (it was split, not smoothed away or cut
  // across), and each group is one piece on its side.
  auto length = [](const TriMesh& mesh, const std::vector<std::pair<int, int>>& edges) {
    double l = 0;
    for (auto [a, b] : edges) l += (mesh.point(VertexHandle(a)) - mesh.point(VertexHandle(b))).norm();
    return l;
  };
  const double before = length(shapes::icosphere(3), border_in);
  const double after = length(r.mesh, attribute_border_edges(r.mesh));
  EXPECT_NEAR(after, before, 0.02 * before);
  for (auto f : r.mesh.faces()) {
    Vec3 c = Vec3::Zero();
    for (auto v : r.mesh.fv_range(f)) c += r.mesh.point(v) / 3;
    if (std::abs(c.z()) > 0.15) {
      EXPECT_EQ(go[static_cast<size_t>(f.idx())], c.z() > 0 ? 1 : 0);
    }
  }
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

// The feature model (core/features/features.h) and one-sided fits: detection, corners, the
// cut mesh, split/collapse bookkeeping, and fits that do not reach across a crease.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "core/features/features.h"
#include "core/fitting/surface_fitter.h"
#include "core/shapes/feature_shapes.h"
#include "core/shapes/generators.h"
#include "core/util/errors.h"

namespace remesh::features {
namespace {

TriMesh cube() {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const std::vector<std::array<int, 3>> f = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                             {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                             {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh_from_arrays(p, f);
}

TEST(FeatureModel, DetectsCreasesAndCorners) {
  TriMesh c = cube();
  const FeatureReport r = mark_features(c, {});
  EXPECT_EQ(r.crease_edges, 12);  // the box's edges, not the face diagonals
  EXPECT_EQ(r.corners, 8);        // three creases meet at each
  EXPECT_EQ(count_feature_edges(c), 12);

  const shapes::CappedCylinder shape;
  TriMesh m = shapes::capped_cylinder_mesh(shape, 0.1, 0.5, 3);
  const FeatureReport rc = mark_features(m, {});
  int64_t rim = 0;
  for (EdgeHandle e : m.edges()) {
    const HalfedgeHandle h = m.halfedge_handle(e, 0);
    const bool on_rim = std::abs(std::abs(m.point(m.from_vertex_handle(h)).z()) - 1) < 1e-12 &&
                        std::abs(std::abs(m.point(m.to_vertex_handle(h)).z()) - 1) < 1e-12 &&
                        std::abs(m.point(m.from_vertex_handle(h)).head<2>().norm() - 1) < 1e-12 &&
                        std::abs(m.point(m.to_vertex_handle(h)).head<2>().norm() - 1) < 1e-12;
    rim += on_rim;
    EXPECT_EQ(m.status(e).feature(), on_rim) << "edge " << e.idx();
  }
  EXPECT_EQ(rc.crease_edges, rim);
  EXPECT_EQ(rc.corners, 0);  // smooth circles
  // 0 = no detection.
  EXPECT_EQ(mark_features(m, {.feature_angle_deg = 0}).crease_edges, 0);
  EXPECT_FALSE(has_interior_features(m));
}

/// A closed cone: apex (0, 0, height), n rim vertices on the unit circle, a base centre.
TriMesh closed_cone(double height, int n = 24) {
  std::vector<Vec3> p = {Vec3(0, 0, height), Vec3(0, 0, 0)};
  std::vector<std::array<int, 3>> f;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    p.emplace_back(std::cos(t), std::sin(t), 0);
    const int a = 2 + i, b = 2 + (i + 1) % n;
    f.push_back({0, a, b});
    f.push_back({1, b, a});
  }
  return mesh_from_arrays(p, f);
}

// Tips (tip_defect_deg): the apex of a sharp cone is a corner, off every feature edge (the rim
// is a crease); a blunt cone's apex and a sphere have none; 0 (the default) marks none.
TEST(FeatureModel, MarksSharpTipsAsCorners) {
  TriMesh sharp = closed_cone(2);  // half-angle 27 deg: a defect of about 200 deg
  const FeatureReport r = mark_features(sharp, {.tip_defect_deg = 150});
  EXPECT_EQ(r.tips, 1);
  EXPECT_EQ(r.crease_edges, 24);  // the rim
  EXPECT_TRUE(is_corner(sharp, VertexHandle(0)));
  EXPECT_TRUE(on_feature(sharp, VertexHandle(0)));
  EXPECT_EQ(feature_degree(sharp, VertexHandle(0)), 0);
  EXPECT_FALSE(is_corner(sharp, VertexHandle(1)));  // the flat base centre
  EXPECT_EQ(mark_features(sharp, {}).tips, 0);
  EXPECT_FALSE(is_corner(sharp, VertexHandle(0)));
  EXPECT_EQ(mark_features(sharp, {.tip_defect_deg = 300}).tips, 0);

  TriMesh blunt = closed_cone(0.5);  // half-angle 63 deg: about 40 deg
  EXPECT_EQ(mark_features(blunt, {.tip_defect_deg = 150}).tips, 0);
  TriMesh sphere = shapes::icosphere(2);
  EXPECT_EQ(mark_features(sphere, {.tip_defect_deg = 150}).tips, 0);
  EXPECT_THROW(mark_features(sphere, {.tip_defect_deg = -1}), InvalidInput);
}

TEST(FeatureModel, DropsShortPieces) {
  // A sphere with a spike: its spokes and the ring around them are sharp, one piece of 10
  // edges, kept at the default length (10) and dropped when pieces must be longer.
  TriMesh s = shapes::icosphere(3);
  const VertexHandle v(0);
  s.set_point(v, 1.3 * s.point(v));
  const FeatureReport kept = mark_features(s, {});
  EXPECT_EQ(kept.crease_edges, 10);
  const FeatureReport r = mark_features(s, {.min_detected_chain = 11});
  EXPECT_EQ(r.crease_edges, 0);
  EXPECT_EQ(r.dropped_short, 10);
  EXPECT_NE(r.describe().find("noise"), std::string::npos);
}

TEST(FeatureModel, CutMeshHasOneSheetPerSide) {
  const shapes::CappedCylinder shape;
  TriMesh m = shapes::capped_cylinder_mesh(shape, 0.2, 0.3, 5);
  const FeatureReport r = mark_features(m, {});
  std::vector<int> source;
  const TriMesh cut = cut_along_features(m, &source);
  EXPECT_EQ(cut.n_faces(), m.n_faces());
  EXPECT_EQ(cut.n_vertices(), m.n_vertices() + static_cast<size_t>(r.crease_edges));  // rims: one copy each
  int64_t boundary = 0;
  for (EdgeHandle e : cut.edges()) boundary += cut.is_boundary(e);
  EXPECT_EQ(boundary, 2 * r.crease_edges);
  for (VertexHandle v : cut.vertices())
    EXPECT_EQ(cut.point(v), m.point(VertexHandle(source[static_cast<size_t>(v.idx())])));
  // Faces keep their corners' positions.
  for (FaceHandle f : m.faces()) {
    auto a = m.cfv_iter(f);
    auto b = cut.cfv_iter(FaceHandle(f.idx()));
    for (int i = 0; i < 3; ++i, ++a, ++b) EXPECT_EQ(m.point(*a), cut.point(*b));
  }
}

TEST(FeatureModel, SplitsAndCollapsesKeepTheBits) {
  const shapes::CappedCylinder shape;
  TriMesh m = shapes::capped_cylinder_mesh(shape, 0.2, 0.0, 1);
  mark_features(m, {});
  const int64_t before = count_feature_edges(m);
  EdgeHandle crease;
  for (EdgeHandle e : m.edges())
    if (m.status(e).feature()) crease = e;
  ASSERT_TRUE(crease.is_valid());
  const HalfedgeHandle h = m.halfedge_handle(crease, 0);
  const Vec3 mid = 0.5 * (m.point(m.from_vertex_handle(h)) + m.point(m.to_vertex_handle(h)));
  const VertexHandle x = split_feature_edge(m, crease, mid);
  EXPECT_EQ(count_feature_edges(m), before + 1);
  EXPECT_EQ(feature_degree(m, x), 2);
  EXPECT_FALSE(is_corner(m, x));
  // Collapse the new vertex back along the crease: the chain keeps its bits.
  HalfedgeHandle back;
  for (HalfedgeHandle g : m.voh_range(x))
    if (m.status(m.edge_handle(g)).feature()) back = g;
  ASSERT_TRUE(m.is_collapse_ok(back));
  const FeatureEdgeMemo memo(m, back);
  m.collapse(back);
  memo.restore(m);
  m.garbage_collection();
  EXPECT_EQ(count_feature_edges(m), before);
}

TEST(OneSidedFits, DoNotReachAcrossACrease) {
  // Edge midpoints next to the rims, on the WALF of a cylinder mesh: with one-sided fits the
  // crease does not pull the cap and the side towards each other.
  const shapes::CappedCylinder shape;
  double errs[2];
  for (int one_sided = 0; one_sided < 2; ++one_sided) {
    TriMesh m = shapes::capped_cylinder_mesh(shape, 0.1, 0.4, 9);
    mark_features(m, {});
    const fitting::SurfaceFitter fit(m, {.degree = 2, .one_sided = one_sided == 1});
    double err = 0;
    for (EdgeHandle e : m.edges()) {
      if (m.status(e).feature()) continue;
      const HalfedgeHandle h = m.halfedge_handle(e, 0);
      const VertexHandle a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
      if (!on_feature(m, a) && !on_feature(m, b)) continue;
      const Vec3 p = fit.project(a, 0.5 * (m.point(a) + m.point(b)));
      err = std::max(err, (p - shape.closest_point(p)).norm());
    }
    errs[one_sided] = err;
  }
  std::printf("midpoints of edges at the creases: WALF error %.3e two-sided, %.3e one-sided\n",
              errs[0], errs[1]);
  EXPECT_LT(errs[1], 0.1 * errs[0]);
  EXPECT_LT(errs[1], 1e-3);
}

}  // namespace
}  // namespace remesh::features

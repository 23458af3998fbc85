// core/geometry/vertex_normals.h: area-weighted normals of known meshes (a flat fan, a unit
// cube's corners, an icosphere's radial directions), the area weighting itself, and the
// fallbacks: unit normals where the weighted ones cancel, (0, 0, 1) where nothing is left.
#include "core/geometry/vertex_normals.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/shapes/generators.h"

namespace remesh::geometry {
namespace {

TEST(VertexNormals, FlatFanPointsUp) {
  // A hexagon fan around the origin in z = 0, counter-clockwise seen from +z.
  std::vector<Vec3> p = {Vec3(0, 0, 0)};
  std::vector<std::array<int, 3>> f;
  for (int k = 0; k < 6; ++k) p.emplace_back(std::cos(k * M_PI / 3), std::sin(k * M_PI / 3), 0);
  for (int k = 0; k < 6; ++k) f.push_back({0, 1 + k, 1 + (k + 1) % 6});
  const auto n = area_weighted_normals(mesh_from_arrays(p, f));
  ASSERT_EQ(n.size(), p.size());
  for (const Vec3& x : n) EXPECT_NEAR((x - Vec3(0, 0, 1)).norm(), 0, 1e-15);
}

TEST(VertexNormals, CubeCornersAreDiagonals) {
  std::vector<Vec3> p;
  for (int i = 0; i < 8; ++i) p.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  // Two outward triangles per face; at every corner the three faces' areas add up equally.
  const std::vector<std::array<int, 3>> f = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6},
                                             {0, 1, 4}, {1, 5, 4}, {2, 6, 3}, {3, 6, 7},
                                             {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  const TriMesh m = mesh_from_arrays(p, f);
  const auto n = area_weighted_normals(m);
  for (VertexHandle v : m.vertices()) {
    const Vec3 outward = (m.point(v) - Vec3(0.5, 0.5, 0.5)).normalized();
    // The corners with two triangles of a face weigh that face twice: the normal leans
    // towards it, but stays in the corner's octant.
    EXPECT_GT(n[v.idx()].dot(outward), 0.9) << v.idx();
    EXPECT_NEAR(n[v.idx()].norm(), 1, 1e-15);
  }
  // Corner 0 (face triangles (0,2,1), (0,1,4), (0,4,2): one of each face): exactly diagonal.
  EXPECT_NEAR((n[0] - Vec3(-1, -1, -1).normalized()).norm(), 0, 1e-15);
}

TEST(VertexNormals, IcosphereNormalsAreRadial) {
  const TriMesh m = shapes::icosphere(3);
  const auto n = area_weighted_normals(m);
  for (VertexHandle v : m.vertices()) EXPECT_GT(n[v.idx()].dot(m.point(v).normalized()), 0.999);
}

TEST(VertexNormals, WeightsAreTwiceTheAreas) {
  // Vertex 0 in a face of area 2 in z = 0 and one of area 1 in x = 0: the normal leans to +z
  // by the ratio of the areas (2 : 1).
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(0, 0, -1)};
  const TriMesh m = mesh_from_arrays(p, {{0, 1, 2}, {0, 2, 3}});
  const auto n = area_weighted_normals(m);
  EXPECT_NEAR((n[0] - Vec3(-1, 0, 2).normalized()).norm(), 0, 1e-15);
  EXPECT_NEAR((n[3] - Vec3(-1, 0, 0)).norm(), 0, 1e-15);  // only the small face
}

TEST(VertexNormals, CancellingWeightsFallBackToUnitNormals) {
  // The fan of vertex 0: one face facing +z with twice-area 4 and two facing -z with 2 each.
  // The weighted sum at 0 is exactly 0; the unit normals sum to -z.
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(0, 2, 0), Vec3(1, 1, 0),
                               Vec3(3, 1, 0)};
  const TriMesh m = mesh_from_arrays(p, {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}});
  const auto n = area_weighted_normals(m);
  EXPECT_EQ(n[0], Vec3(0, 0, -1));
  EXPECT_EQ(n[2], Vec3(0, 0, 1));  // 4 - 2: the weighted sum, not the unit sum (0)
  EXPECT_EQ(n[1], Vec3(0, 0, 1));
  EXPECT_EQ(n[4], Vec3(0, 0, -1));
}

TEST(VertexNormals, ZeroAreaFacesAndIsolatedVerticesGiveZ) {
  // Every face of the fan has zero area (collinear corners), and vertex 3 has no face.
  const std::vector<Vec3> p = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(5, 5, 5)};
  const auto n = area_weighted_normals(mesh_from_arrays(p, {{0, 1, 2}}));
  ASSERT_EQ(n.size(), 4u);
  for (const Vec3& x : n) EXPECT_EQ(x, Vec3(0, 0, 1));
}

}  // namespace
}  // namespace remesh::geometry

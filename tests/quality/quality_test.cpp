#include "core/quality/quality.h"

#include <gtest/gtest.h>

#include <cmath>

namespace remesh {
namespace {

// A closed octahedron: 6 vertices, 8 faces, all angles 60 degrees.
TriMesh octahedron() {
  std::vector<Vec3> p = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<int, 3>> f = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4},
                                       {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  return mesh_from_arrays(p, f);
}

TEST(Quality, EnergyIsTwoForEquilateralAndLargerOtherwise) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0.5, std::sqrt(3.0) / 2, 0);
  EXPECT_NEAR(quality::triangle_energy(a, b, c), 2.0, 1e-14);
  EXPECT_GT(quality::triangle_energy(a, b, Vec3(0.3, 0.2, 0)), 2.0);
  EXPECT_TRUE(std::isinf(quality::triangle_energy(a, b, Vec3(2, 0, 0))));
  // Scale and rotation invariance.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const Vec3 c2(0.3, 0.2, 0);
  EXPECT_NEAR(quality::triangle_energy(5 * R * a, 5 * R * b, 5 * R * c2),
              quality::triangle_energy(a, b, c2), 1e-12);
}

TEST(Quality, OctahedronReport) {
  const auto q = quality::quality_report(octahedron());
  EXPECT_EQ(q.vertices, 6);
  EXPECT_EQ(q.faces, 8);
  EXPECT_EQ(q.edges, 12);
  EXPECT_NEAR(q.min_angle_deg, 60, 1e-9);
  EXPECT_NEAR(q.max_angle_deg, 60, 1e-9);
  EXPECT_EQ(q.valence_min, 4);
  EXPECT_EQ(q.valence_max, 4);
  EXPECT_EQ(q.folded, 0);
  EXPECT_NEAR(q.energy, 16, 1e-9);
  // All 24 angles are 60 degrees: they sit at the 50/60 bin boundary, nowhere else.
  EXPECT_EQ(q.angle_histogram[5] + q.angle_histogram[6], 24);
  int64_t total = 0;
  for (auto c : q.angle_histogram) total += c;
  EXPECT_EQ(total, 24);
}

TEST(Quality, DetectsAFoldedTriangle) {
  // A flat 3x3 grid patch; pushing the centre vertex across its neighbours folds faces.
  std::vector<Vec3> p;
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) p.emplace_back(i, j, 0);
  std::vector<std::array<int, 3>> f;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      const int a = j * 4 + i;
      f.push_back({a, a + 1, a + 5});
      f.push_back({a, a + 5, a + 4});
    }
  auto mesh = mesh_from_arrays(p, f);
  EXPECT_EQ(quality::count_folded(mesh), 0);
  mesh.set_point(VertexHandle(5), Vec3(2.6, 2.4, 0));  // vertex (1,1) moved past (2,2)
  const auto folded = quality::folded_faces(mesh);
  EXPECT_GT(quality::count_folded(mesh), 0);
  // Every folded face touches the moved vertex.
  for (auto fh : mesh.faces()) {
    if (!folded[fh.idx()]) continue;
    bool touches = false;
    for (auto v : mesh.fv_range(fh)) touches |= v.idx() == 5;
    EXPECT_TRUE(touches) << "face " << fh.idx();
  }
}

}  // namespace
}  // namespace remesh

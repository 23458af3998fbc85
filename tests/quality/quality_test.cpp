#include "core/quality/quality.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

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

TEST(Quality, ReportAndFoldsAreTheSameForEveryThreadCountAndMatchAPlainLoop) {
  // A 90 x 90 grid (16 200 faces: several of the fixed chunks), jittered out of its plane, with
  // 30 vertices pushed across a neighbour so that faces fold.
  constexpr int n = 91;
  std::vector<Vec3> p;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(-0.2, 0.2);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) p.emplace_back(i + jitter(rng), j + jitter(rng), jitter(rng));
  std::vector<std::array<int, 3>> f;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      const int a = j * n + i;
      f.push_back({a, a + 1, a + n + 1});
      f.push_back({a, a + n + 1, a + n});
    }
  for (int k = 0; k < 30; ++k) {
    const int v = (7 + 3 * k) * n + 11 + 2 * k;
    p[v] += Vec3(1.6, 1.4, 0);
  }
  const auto mesh = mesh_from_arrays(p, f);

  // The plain loop, in face and edge order.
  double amin = 1e300, amax = 0, energy = 0, esum = 0, emin = 1e300, emax = 0;
  std::array<int64_t, 18> histogram{};
  for (auto fh : mesh.faces()) {
    std::array<Vec3, 3> t;
    int i = 0;
    for (auto v : mesh.fv_range(fh)) t[i++] = mesh.point(v);
    for (int c = 0; c < 3; ++c) {
      const Vec3 u = t[(c + 1) % 3] - t[c], w = t[(c + 2) % 3] - t[c];
      const double a = std::atan2(u.cross(w).norm(), u.dot(w)) * 180 / M_PI;
      amin = std::min(amin, a);
      amax = std::max(amax, a);
      ++histogram[static_cast<size_t>(std::clamp(static_cast<int>(a / 10), 0, 17))];
    }
    energy += quality::triangle_energy(t[0], t[1], t[2]);
  }
  for (auto e : mesh.edges()) {
    const double l = mesh.calc_edge_length(e);
    emin = std::min(emin, l), emax = std::max(emax, l), esum += l;
  }

  const auto one = quality::quality_report(mesh, 1);
  EXPECT_GT(one.folded, 0);
  EXPECT_NEAR(one.min_angle_deg, amin, 1e-9);
  EXPECT_NEAR(one.max_angle_deg, amax, 1e-9);
  EXPECT_EQ(one.energy, energy);  // summed in the same (face) order: the same double
  EXPECT_EQ(one.edge_mean, esum / static_cast<double>(mesh.n_edges()));
  EXPECT_EQ(one.edge_min, emin);
  EXPECT_EQ(one.edge_max, emax);
  int64_t moved = 0;
  for (size_t k = 0; k < histogram.size(); ++k) moved += std::abs(one.angle_histogram[k] - histogram[k]);
  EXPECT_LE(moved, 2);  // at most an angle on a bin boundary, rounded apart by the two formulas
  int64_t total = 0;
  for (auto c : one.angle_histogram) total += c;
  EXPECT_EQ(total, 3 * static_cast<int64_t>(mesh.n_faces()));

  const auto folds_one = quality::folded_faces(mesh, 1);
  EXPECT_EQ(std::count(folds_one.begin(), folds_one.end(), true), one.folded);
  for (int threads : {2, 3, 8}) {
    const auto q = quality::quality_report(mesh, threads);
    EXPECT_EQ(q.min_angle_deg, one.min_angle_deg) << threads;
    EXPECT_EQ(q.max_angle_deg, one.max_angle_deg) << threads;
    EXPECT_EQ(q.angle_histogram, one.angle_histogram) << threads;
    EXPECT_EQ(q.energy, one.energy) << threads;
    EXPECT_EQ(q.edge_mean, one.edge_mean) << threads;
    EXPECT_EQ(q.folded, one.folded) << threads;
    EXPECT_EQ(quality::folded_faces(mesh, threads), folds_one) << threads;
    EXPECT_EQ(quality::count_folded(mesh, threads), one.folded) << threads;
    EXPECT_EQ(quality::min_angle(mesh, threads), quality::min_angle(mesh, 1)) << threads;
  }
  EXPECT_NEAR(quality::min_angle(mesh, 1) * 180 / M_PI, amin, 1e-9);
}

}  // namespace
}  // namespace remesh

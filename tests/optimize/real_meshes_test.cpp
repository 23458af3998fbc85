// Robustness on real meshes (REMESH_REAL_DATA): closed, open with holes, CAD with sharp
// features. No crash, no new folds, the minimum angle improves and the maximum angle does not
// grow; boundary vertices stay fixed.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/io/mesh_io.h"
#include "core/optimize/optimize.h"
#include "core/quality/quality.h"

namespace remesh::optimize {
namespace {

void run_case(const std::string& name, int iterations) {
  const std::string path = std::string(REMESH_REAL_DATA) + "/" + name + ".obj";
  TriMesh mesh = io::read_mesh_file(path);
  const auto q0 = quality::quality_report(mesh);
  std::vector<Vec3> boundary;
  for (auto v : mesh.vertices())
    if (mesh.is_boundary(v)) boundary.push_back(mesh.point(v));
  OptimizeOptions o;
  o.fit.degree = 2;
  const auto t0 = std::chrono::steady_clock::now();
  int done = 0;
  for (int it = 0; it < iterations; ++it, ++done)
    if (!optimize_iteration(mesh, o).accepted) break;
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto q = quality::quality_report(mesh);
  std::printf("%-15s V=%6lld  min %6.2f -> %6.2f  max %6.2f -> %6.2f  valence %d..%d -> %d..%d  "
              "folded %lld -> %lld  (%d it, %.1f s)\n",
              name.c_str(), static_cast<long long>(q0.vertices), q0.min_angle_deg,
              q.min_angle_deg, q0.max_angle_deg, q.max_angle_deg, q0.valence_min, q0.valence_max,
              q.valence_min, q.valence_max, static_cast<long long>(q0.folded),
              static_cast<long long>(q.folded), done, secs);
  EXPECT_EQ(q.vertices, q0.vertices);
  EXPECT_LE(q.folded, q0.folded) << name;
  EXPECT_GT(q.min_angle_deg, q0.min_angle_deg) << name;
  // Nor does the largest angle grow (it did on the teapot, 153.8 -> 170.8 degrees, before
  // flips were kept from making worse triangles of boundary vertices; now 135.4).
  EXPECT_LT(q.max_angle_deg, q0.max_angle_deg) << name;
  size_t k = 0;
  for (auto v : mesh.vertices())
    if (mesh.is_boundary(v)) {
      ASSERT_LT(k, boundary.size());
      EXPECT_EQ(mesh.point(v), boundary[k++]) << name << " boundary vertex moved";
    }
}

TEST(RealMeshes, Spot) { run_case("spot", 5); }
TEST(RealMeshes, Fandisk) { run_case("fandisk", 5); }
// The teapot: open, with seams of coincident boundary curves; min angle 3.35 -> 8.09,
// max 153.8 -> 135.4 degrees, 1 -> 0 folds.
TEST(RealMeshes, Teapot) { run_case("teapot", 5); }
TEST(RealMeshes, StanfordBunny) { run_case("stanford-bunny", 3); }

}  // namespace
}  // namespace remesh::optimize

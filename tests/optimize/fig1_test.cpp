// Paper Fig. 1 / docs/ALGORITHMS.md §10.4: 40x40 lat-long mesh of the spherical-harmonic surface
// (eps = 0.5), optimized with quadratic WALF: vertex count unchanged, min angle >= 30 deg,
// max angle <= 105 deg, valences 5..7 (paper: 29.9 / 109.1 deg, valences 5-7).
#include <gtest/gtest.h>

#include <cmath>

#include "core/optimize/optimize.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"

namespace remesh::optimize {
namespace {

TEST(Fig1, HarmonicLatLongMesh) {
  const auto surf = shapes::parse_reference("harmonic:eps=0.5");
  auto mesh = shapes::latlong_mesh(*surf, 40, 40);
  const auto q0 = quality::quality_report(mesh);
  // Runs until the acceptance rule of §4.8 stops the loop (cap 100 iterations).
  ASSERT_EQ(q0.vertices, 1562);
  ASSERT_EQ(q0.faces, 3120);
  std::printf("Fig. 1  it  min_angle  max_angle  valence  folded  energy   ref_dist_max\n");
  std::printf("        %2d  %9.2f  %9.2f  %3d..%-3d  %6lld  %8.1f\n", 0, q0.min_angle_deg,
              q0.max_angle_deg, q0.valence_min, q0.valence_max,
              static_cast<long long>(q0.folded), q0.energy);
  OptimizeOptions opt;
  opt.fit.degree = 2;
  quality::QualityReport q;
  for (int it = 1; it <= 100; ++it) {
    const auto r = optimize_iteration(mesh, opt);
    q = quality::quality_report(mesh);
    double dmax = 0;
    for (auto v : mesh.vertices())
      dmax = std::max(dmax, (mesh.point(v) - surf->closest_point(mesh.point(v))).norm());
    std::printf("        %2d  %9.2f  %9.2f  %3d..%-3d  %6lld  %8.1f  %.2e  flips %lld/%lld%s%s\n",
                it, q.min_angle_deg, q.max_angle_deg, q.valence_min, q.valence_max,
                static_cast<long long>(q.folded), q.energy, dmax,
                static_cast<long long>(r.valence_flips), static_cast<long long>(r.energy_flips),
                r.smoothed ? " smoothed" : "", r.accepted ? "" : " rejected");
    if (!r.accepted) break;
  }
  std::printf("paper: 3.2/140.6 -> 29.9/109.1 deg, valences 5..7\n");
  EXPECT_EQ(q.vertices, 1562);
  EXPECT_EQ(q.faces, 3120);
  EXPECT_GE(q.min_angle_deg, 30.0);
  EXPECT_LE(q.max_angle_deg, 105.0);
  EXPECT_GE(q.valence_min, 5);
  EXPECT_LE(q.valence_max, 7);
  EXPECT_EQ(q.folded, 0);
}

}  // namespace
}  // namespace remesh::optimize

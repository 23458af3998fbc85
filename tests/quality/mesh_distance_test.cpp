// quality::MeshDistance: the grid search against brute force over every face, and the early
// exit of within/covers against the full minimum.
#include "core/quality/mesh_distance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "core/shapes/generators.h"

namespace remesh::quality {
namespace {

double brute_force(const TriMesh& m, const Vec3& p) {
  double best = std::numeric_limits<double>::infinity();
  for (auto f : m.faces()) {
    auto it = m.cfv_iter(f);
    const Vec3 a = m.point(*it), b = m.point(*++it), c = m.point(*++it);
    best = std::min(best, (p - closest_on_triangle(p, a, b, c)).norm());
  }
  return best;
}

TEST(MeshDistance, MatchesBruteForceAndWithinAgrees) {
  const TriMesh sphere = shapes::icosphere(3);  // edges about 0.15
  const double r = 0.1;
  const MeshDistance d(sphere, r);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1), radial(0.85, 1.15);
  int inside = 0, outside = 0;
  for (int i = 0; i < 2000; ++i) {
    Vec3 p(u(rng), u(rng), u(rng));
    if (p.norm() < 1e-3) continue;
    p = p.normalized() * radial(rng);
    const double exact = brute_force(sphere, p);
    const double grid = d(p);
    if (exact <= r) {
      EXPECT_NEAR(grid, exact, 1e-14) << i;
      EXPECT_TRUE(d.within(p)) << i << " at " << exact;
      ++inside;
    } else {
      EXPECT_TRUE(std::isinf(grid)) << i;
      EXPECT_FALSE(d.within(p)) << i << " at " << exact;
      ++outside;
    }
  }
  EXPECT_GT(inside, 500);
  EXPECT_GT(outside, 500);
  // covers: the sphere's own vertices; a bigger sphere's are 0.2 away.
  EXPECT_TRUE(d.covers(sphere));
  EXPECT_FALSE(d.covers(shapes::icosphere(2, 1.2)));
  EXPECT_TRUE(MeshDistance(sphere, 0.25).covers(shapes::icosphere(2, 1.2)));
}

}  // namespace
}  // namespace remesh::quality

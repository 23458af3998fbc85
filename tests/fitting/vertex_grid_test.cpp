// VertexGrid: the k nearest points, against a brute-force search, where the density varies by
// orders of magnitude (a lat-long sphere's poles), with coincident points, and for queries far
// outside the points' box.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "core/fitting/vertex_grid.h"
#include "core/shapes/reference_surfaces.h"
#include "core/shapes/generators.h"

namespace remesh::fitting {
namespace {

/// The squared distances of the k nearest points to p, nearest first (brute force).
std::vector<double> brute_nearest(const std::vector<Vec3>& pts, const Vec3& p, int k) {
  std::vector<double> d;
  for (const auto& q : pts) d.push_back((q - p).squaredNorm());
  std::sort(d.begin(), d.end());
  d.resize(std::min<size_t>(static_cast<size_t>(k), d.size()));
  return d;
}

TEST(VertexGrid, NearestMatchesBruteForce) {
  const TriMesh sphere = shapes::latlong_mesh(shapes::Sphere(1.0), 40, 80);
  std::vector<Vec3> pts;
  for (auto v : sphere.vertices()) pts.push_back(sphere.point(v));
  for (int i = 0; i < 5; ++i) pts.push_back(pts[7]);  // coincident points
  const double h = 2 * M_PI / 80;                        // about the mean edge
  std::mt19937 rng(3);
  std::uniform_int_distribution<size_t> pick(0, pts.size() - 1);
  std::normal_distribution<double> jitter(0, 1);
  for (double cell : {h, 0.3 * h, 5 * h}) {
    const VertexGrid grid(pts, cell);
    std::vector<int> out;
    for (int q = 0; q < 1000; ++q) {
      // Near a point, a few edges away, or far outside the box (up to 4 radii).
      const double spread = q % 3 == 0 ? 0.1 * h : q % 3 == 1 ? 3 * h : 4.0;
      const Vec3 p = pts[pick(rng)] + spread * Vec3(jitter(rng), jitter(rng), jitter(rng));
      for (int k : {1, 12}) {
        grid.nearest(p, k, out);
        const auto want = brute_nearest(pts, p, k);
        ASSERT_EQ(out.size(), want.size());
        for (size_t i = 0; i < out.size(); ++i)
          ASSERT_EQ((pts[static_cast<size_t>(out[i])] - p).squaredNorm(), want[i])
              << "cell " << cell << ", query " << q << ", k " << k << ", rank " << i;
      }
    }
  }
}

}  // namespace
}  // namespace remesh::fitting

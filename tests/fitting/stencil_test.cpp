// §12.2: stencil sizes on a regular hexagonal patch equal the table of §1.3.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <vector>

#include "core/fitting/stencil.h"
#include "tests/fitting/test_meshes.h"

namespace remesh::fitting {
namespace {

TEST(Stencil, RegularHexPatchSizes) {
  const TriMesh mesh = testing::hex_patch(8, 1.0, [](double, double) { return 0.0; });
  const MeshAdjacency adj = MeshAdjacency::build(mesh);
  ASSERT_EQ(adj.valence(0), 6);
  StencilBuilder sb(adj);
  std::vector<int> st;
  const int expected[] = {0, 6, 12, 18, 30, 36, 54};
  std::printf("  d  ring  size (noise-free)   ring  size (noisy)\n");
  for (int d = 1; d <= 6; ++d) {
    sb.build(0, default_ring(d, false), st);
    const size_t n0 = st.size();
    EXPECT_EQ(static_cast<int>(n0), expected[d]) << "d=" << d;
    sb.build(0, default_ring(d, true), st);
    const double rn = default_ring(d, true);
    const int k = static_cast<int>(rn);
    const int noisy = 3 * k * (k + 1) + (rn > k ? 6 * k : 0);
    EXPECT_EQ(static_cast<int>(st.size()), noisy) << "noisy d=" << d;
    std::printf("  %d  %.1f   %zu                 %.1f   %zu\n", d, default_ring(d, false), n0, rn,
                st.size());
    EXPECT_GE(static_cast<int>(n0), min_points(d));
  }
  // k-ring = 3k(k+1), +6k for the half ring, up to truncation at 128.
  for (int k = 1; k <= 6; ++k) {
    sb.build(0, k, st, 1000);
    EXPECT_EQ(static_cast<int>(st.size()), 3 * k * (k + 1));
    sb.build(0, k + 0.5, st, 1000);
    EXPECT_EQ(static_cast<int>(st.size()), 3 * k * (k + 1) + 6 * k);
  }
  sb.build(0, 7, st);
  EXPECT_EQ(st.size(), 128u);
}

TEST(Stencil, BfsOrderAndNoCentre) {
  const TriMesh mesh = testing::hex_patch(4, 1.0, [](double, double) { return 0.0; });
  const MeshAdjacency adj = MeshAdjacency::build(mesh);
  StencilBuilder sb(adj);
  std::vector<int> st;
  sb.build(0, 2.5, st);
  ASSERT_EQ(st.size(), 30u);
  for (int i = 0; i < 6; ++i) EXPECT_EQ(mesh.find_halfedge(VertexHandle(0), VertexHandle(st[i])).is_valid(), true);
  for (int x : st) EXPECT_NE(x, 0);
  std::sort(st.begin(), st.end());
  EXPECT_EQ(std::unique(st.begin(), st.end()), st.end());
}

TEST(Stencil, BoundaryVertexOneSided) {
  const TriMesh mesh = testing::hex_patch(3, 1.0, [](double, double) { return 0.0; });
  const MeshAdjacency adj = MeshAdjacency::build(mesh);
  StencilBuilder sb(adj);
  std::vector<int> st;
  for (auto v : mesh.vertices()) {
    if (!mesh.is_boundary(v)) continue;
    sb.build(v.idx(), 1, st);
    EXPECT_EQ(static_cast<int>(st.size()), adj.valence(v.idx()));
    EXPECT_GE(st.size(), 2u);
  }
}

TEST(Stencil, TruncationKeepsPointsAllAround) {
  // A valence-300 wheel: the 1-ring exceeds the 128-point cap. The stencil must sample the
  // whole ring (an evenly spaced subset), not the first 128 in rotation order (a 154-degree
  // wedge, which makes the fit one-sided).
  const int n = 300;
  std::vector<Vec3> pts{Vec3::Zero()};
  std::vector<std::array<int, 3>> faces;
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n;
    pts.emplace_back(std::cos(t), std::sin(t), 0);
    faces.push_back({0, 1 + i, 1 + (i + 1) % n});
  }
  const TriMesh mesh = mesh_from_arrays(pts, faces);
  const MeshAdjacency adj = MeshAdjacency::build(mesh);
  StencilBuilder sb(adj);
  std::vector<int> st;
  sb.build(0, 1, st, 128);
  ASSERT_EQ(st.size(), 128u);
  std::vector<double> angles;
  for (int j : st) angles.push_back(std::atan2(pts[j].y(), pts[j].x()));
  std::sort(angles.begin(), angles.end());
  double gap = 2 * M_PI - (angles.back() - angles.front());
  for (size_t i = 1; i < angles.size(); ++i) gap = std::max(gap, angles[i] - angles[i - 1]);
  EXPECT_LT(gap, 2.5 * 2 * M_PI / 128) << "largest angular gap in the truncated stencil";
  std::sort(st.begin(), st.end());
  EXPECT_EQ(std::unique(st.begin(), st.end()), st.end());
}

}  // namespace
}  // namespace remesh::fitting

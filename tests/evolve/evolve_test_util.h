#pragma once
// Helpers shared by the evolve tests.

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "core/mesh/tri_mesh.h"

namespace remesh::evolve::testing {

/// Square grid of (2n+1)^2 points in z = 0 with spacing h centred at the origin, interior
/// points jittered by up to `jitter` h, split into triangles along alternating diagonals.
inline TriMesh plane_patch(int n, double h, double jitter, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  const int s = 2 * n + 1;
  std::vector<Vec3> pts;
  for (int j = 0; j < s; ++j)
    for (int i = 0; i < s; ++i) {
      const bool border = i == 0 || j == 0 || i == s - 1 || j == s - 1;
      const double jx = border ? 0 : jitter * h * U(rng), jy = border ? 0 : jitter * h * U(rng);
      pts.emplace_back((i - n) * h + jx, (j - n) * h + jy, 0.0);
    }
  std::vector<std::array<int, 3>> faces;
  for (int j = 0; j + 1 < s; ++j)
    for (int i = 0; i + 1 < s; ++i) {
      const int a = j * s + i, b = a + 1, c = a + s, d = c + 1;
      if ((i + j) % 2 == 0) {
        faces.push_back({a, b, d});
        faces.push_back({a, d, c});
      } else {
        faces.push_back({a, b, c});
        faces.push_back({b, d, c});
      }
    }
  return mesh_from_arrays(pts, faces);
}

inline Eigen::MatrixX3d positions(const TriMesh& mesh) {
  Eigen::MatrixX3d X(mesh.n_vertices(), 3);
  for (auto v : mesh.vertices()) X.row(v.idx()) = mesh.point(v).transpose();
  return X;
}

inline double mean_edge(const TriMesh& mesh) {
  double s = 0;
  for (auto e : mesh.edges()) s += mesh.calc_edge_length(e);
  return s / static_cast<double>(mesh.n_edges());
}

/// Observed orders log(e_{k-1}/e_k)/log(h_{k-1}/h_k).
inline std::vector<double> orders(const std::vector<double>& h, const std::vector<double>& e) {
  std::vector<double> o;
  for (size_t k = 1; k < e.size(); ++k) o.push_back(std::log(e[k - 1] / e[k]) / std::log(h[k - 1] / h[k]));
  return o;
}

}  // namespace remesh::evolve::testing

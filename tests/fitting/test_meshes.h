#pragma once
// Small hand-made meshes for the fitting tests (no dependency on core/shapes).

#include <cmath>
#include <functional>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::fitting::testing {

/// Triangular-lattice patch of "radius" n (hexagon, 3n(n+1)+1 vertices) in the plane z = 0
/// with spacing h; vertex 0 is the centre. `height` maps (x, y) to z. Jitter (fraction of h)
/// is applied centrally symmetric (x -> -x gets the opposite jitter) when `symmetric`.
inline TriMesh hex_patch(int n, double h, const std::function<double(double, double)>& height,
                         double jitter = 0, bool symmetric = true, unsigned seed = 1) {
  std::map<std::pair<int, int>, int> index;
  std::vector<Vec3> pts;
  std::vector<std::pair<int, int>> coords;
  auto in_hex = [n](int i, int j) { return std::abs(i) <= n && std::abs(j) <= n && std::abs(i + j) <= n; };
  coords.push_back({0, 0});
  for (int r = 1; r <= n; ++r)
    for (int i = -r; i <= r; ++i)
      for (int j = -r; j <= r; ++j)
        if (in_hex(i, j) && std::max({std::abs(i), std::abs(j), std::abs(i + j)}) == r)
          coords.push_back({i, j});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1, 1);
  std::map<std::pair<int, int>, std::pair<double, double>> jit;
  for (auto [i, j] : coords) {
    if (jit.count({i, j})) continue;
    const double a = jitter * h * U(rng), b = jitter * h * U(rng);
    jit[{i, j}] = {a, b};
    if (symmetric) jit[{-i, -j}] = {-a, -b};
  }
  if (symmetric) jit[{0, 0}] = {0, 0};
  for (auto [i, j] : coords) {
    const double x = h * (i + 0.5 * j) + jit[{i, j}].first;
    const double y = h * (std::sqrt(3.0) / 2 * j) + jit[{i, j}].second;
    index[{i, j}] = static_cast<int>(pts.size());
    pts.emplace_back(x, y, height(x, y));
  }
  std::vector<std::array<int, 3>> faces;
  for (auto [i, j] : coords) {
    if (in_hex(i + 1, j) && in_hex(i, j + 1))
      faces.push_back({index[{i, j}], index[{i + 1, j}], index[{i, j + 1}]});
    if (in_hex(i + 1, j) && in_hex(i + 1, j - 1))
      faces.push_back({index[{i, j}], index[{i + 1, j - 1}], index[{i + 1, j}]});
  }
  return mesh_from_arrays(pts, faces);
}

/// Icosahedron subdivided `level` times, projected to the sphere of radius r.
inline TriMesh ico_sphere(int level, double r = 1.0) {
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec3> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                         {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<int, 3>> f = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                                       {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                                       {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                                       {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& x : p) x.normalize();
  for (int l = 0; l < level; ++l) {
    std::map<std::pair<int, int>, int> mid;
    auto midpoint = [&](int a, int b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      p.push_back((p[a] + p[b]).normalized());
      return mid[key] = static_cast<int>(p.size()) - 1;
    };
    std::vector<std::array<int, 3>> g;
    for (auto [a, b, c] : f) {
      const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
      g.push_back({a, ab, ca});
      g.push_back({b, bc, ab});
      g.push_back({c, ca, bc});
      g.push_back({ab, bc, ca});
    }
    f = std::move(g);
  }
  for (auto& x : p) x *= r;
  return mesh_from_arrays(p, f);
}

/// Lat-long sphere (docs/ALGORITHMS.md §10.4 connectivity) of radius r: valence-n_phi poles.
inline TriMesh latlong_sphere(int n_theta, int n_phi, double r = 1.0) {
  std::vector<Vec3> p;
  p.emplace_back(0, 0, r);  // north
  for (int i = 1; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) {
      const double th = M_PI * i / n_theta, ph = 2 * M_PI * j / n_phi;
      p.emplace_back(r * std::sin(th) * std::cos(ph), r * std::sin(th) * std::sin(ph),
                     r * std::cos(th));
    }
  p.emplace_back(0, 0, -r);  // south
  const int S = static_cast<int>(p.size()) - 1;
  auto id = [&](int i, int j) { return 1 + (i - 1) * n_phi + ((j % n_phi) + n_phi) % n_phi; };
  std::vector<std::array<int, 3>> f;
  for (int j = 0; j < n_phi; ++j) f.push_back({0, id(1, j), id(1, j + 1)});
  for (int i = 1; i < n_theta - 1; ++i)
    for (int j = 0; j < n_phi; ++j) {
      f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  for (int j = 0; j < n_phi; ++j) f.push_back({id(n_theta - 1, j), S, id(n_theta - 1, j + 1)});
  return mesh_from_arrays(p, f);
}

}  // namespace remesh::fitting::testing

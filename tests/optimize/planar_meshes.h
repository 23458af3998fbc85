#pragma once
// Small planar meshes for the optimizer and flip tests (generated in code).

#include <random>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::testing_meshes {

/// n x n grid of unit squares in the plane z = 0, each split along a diagonal, interior
/// vertices jittered by up to `jitter` (uniform per axis) with a fixed seed. `alternate`
/// flips the diagonal in every other square (valences 4 and 8).
inline TriMesh jittered_grid(int n, double jitter, unsigned seed = 7, bool alternate = false) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-jitter, jitter);
  std::vector<Vec3> p;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      Vec3 x(i, j, 0);
      if (i > 0 && j > 0 && i < n && j < n) x += Vec3(u(rng), u(rng), 0);
      p.push_back(x);
    }
  std::vector<std::array<int, 3>> f;
  auto id = [n](int i, int j) { return j * (n + 1) + i; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      if (alternate && (i + j) % 2) {
        f.push_back({id(i, j), id(i + 1, j), id(i, j + 1)});
        f.push_back({id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      } else {
        f.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
        f.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
      }
    }
  return mesh_from_arrays(p, f);
}

}  // namespace remesh::testing_meshes

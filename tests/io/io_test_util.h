#pragma once
// Small meshes shared by the io tests.
#include <cmath>
#include <random>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::io::testing {

/// A UV sphere (closed, genus 0) with n_lat x n_lon quads split into triangles, poles shared.
inline TriMesh uv_sphere(int n_lat, int n_lon, double radius = 1.0) {
  std::vector<Vec3> pts;
  std::vector<std::array<int, 3>> tris;
  pts.push_back({0, 0, radius});
  for (int i = 1; i < n_lat; ++i) {
    const double th = M_PI * i / n_lat;
    for (int j = 0; j < n_lon; ++j) {
      const double ph = 2 * M_PI * j / n_lon;
      pts.push_back(radius * Vec3(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph),
                                  std::cos(th)));
    }
  }
  pts.push_back({0, 0, -radius});
  const int south = static_cast<int>(pts.size()) - 1;
  auto id = [&](int i, int j) { return 1 + (i - 1) * n_lon + (j % n_lon); };
  for (int j = 0; j < n_lon; ++j) tris.push_back({0, id(1, j), id(1, j + 1)});
  for (int i = 1; i + 1 < n_lat; ++i)
    for (int j = 0; j < n_lon; ++j) {
      tris.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      tris.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  for (int j = 0; j < n_lon; ++j) tris.push_back({south, id(n_lat - 1, j + 1), id(n_lat - 1, j)});
  return mesh_from_arrays(pts, tris);
}

/// The sphere with every coordinate perturbed by random bits (needs all 17 digits to print).
inline TriMesh noisy_sphere(int n_lat, int n_lon, unsigned seed = 7) {
  TriMesh m = uv_sphere(n_lat, n_lon);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1e-3, 1e-3);
  for (auto v : m.vertices()) m.point(v) += Vec3(u(rng), u(rng), u(rng)) * 1.2345678901234567;
  return m;
}

inline Eigen::AlignedBox3d bbox(const TriMesh& m) {
  Eigen::AlignedBox3d b;
  for (auto v : m.vertices()) b.extend(m.point(v));
  return b;
}

/// Sum over the faces of det(p0, p1, p2) / 6: the enclosed volume of a closed mesh, positive
/// when its faces are counter-clockwise seen from outside.
inline double signed_volume(const TriMesh& m) {
  double v = 0;
  for (auto f : m.faces()) {
    Vec3 p[3];
    int k = 0;
    for (auto u : m.fv_range(f)) p[k++] = m.point(u);
    v += p[0].dot(p[1].cross(p[2])) / 6;
  }
  return v;
}

}  // namespace remesh::io::testing

#pragma once
// Small mesh measurements shared by the shapes tests (kept here so the tests depend only on
// the module under test).

#include <algorithm>
#include <cmath>
#include <set>

#include "core/mesh/tri_mesh.h"

namespace remesh::test {

inline Vec3 face_cross(const TriMesh& m, FaceHandle f) {
  auto h = m.halfedge_handle(f);
  const Vec3 a = m.point(m.from_vertex_handle(h));
  const Vec3 b = m.point(m.to_vertex_handle(h));
  const Vec3 c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
  return (b - a).cross(c - a);
}

inline int euler_characteristic(const TriMesh& m) {
  return static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) +
         static_cast<int>(m.n_faces());
}

/// Closed 2-manifold: no boundary halfedge, every vertex manifold, no isolated vertex.
inline bool is_closed_manifold(const TriMesh& m) {
  for (auto h : m.halfedges())
    if (m.is_boundary(h)) return false;
  for (auto v : m.vertices())
    if (m.is_isolated(v) || !m.is_manifold(v)) return false;
  return m.n_faces() > 0;
}

inline double signed_volume(const TriMesh& m) {
  double vol = 0.0;
  for (auto f : m.faces()) {
    auto h = m.halfedge_handle(f);
    const Vec3 a = m.point(m.from_vertex_handle(h));
    const Vec3 b = m.point(m.to_vertex_handle(h));
    const Vec3 c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
    vol += a.dot(b.cross(c));
  }
  return vol / 6.0;
}

inline double mean_edge_length(const TriMesh& m) {
  double s = 0.0;
  for (auto e : m.edges()) s += m.calc_edge_length(e);
  return s / static_cast<double>(m.n_edges());
}

/// Min and max interior angle over all faces, in degrees.
inline std::pair<double, double> angle_range_deg(const TriMesh& m) {
  double lo = 180.0, hi = 0.0;
  for (auto f : m.faces()) {
    Vec3 p[3];
    int i = 0;
    for (auto v : m.fv_range(f)) p[i++] = m.point(v);
    for (int k = 0; k < 3; ++k) {
      const Vec3 u = p[(k + 1) % 3] - p[k], w = p[(k + 2) % 3] - p[k];
      const double a = std::atan2(u.cross(w).norm(), u.dot(w)) * 180.0 / M_PI;
      lo = std::min(lo, a);
      hi = std::max(hi, a);
    }
  }
  return {lo, hi};
}

/// docs/ALGORITHMS.md §7.1: face t is folded if N_t . sum_{t' shares a vertex with t, t' != t} N_t' < 0
/// (N = cross product = twice-area-weighted normal).
inline int count_folds(const TriMesh& m) {
  int folds = 0;
  for (auto f : m.faces()) {
    std::set<int> ring;
    for (auto v : m.fv_range(f))
      for (auto g : m.vf_range(v))
        if (g != f) ring.insert(g.idx());
    Vec3 avg = Vec3::Zero();
    for (int g : ring) avg += face_cross(m, FaceHandle(g));
    if (face_cross(m, f).dot(avg) < 0.0) ++folds;
  }
  return folds;
}

}  // namespace remesh::test

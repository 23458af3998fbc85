#include "core/optimize/smoothing.h"

#include <algorithm>
#include <cmath>

#include "core/util/parallel.h"
#include "core/optimize/variational_step.h"
#include "core/quality/quality.h"

namespace remesh::optimize {

Vec3 laplacian_displacement(const TriMesh& mesh, VertexHandle v) {
  const Vec3& x = mesh.point(v);
  Vec3 sum = Vec3::Zero();
  double wsum = 0;
  for (auto h : mesh.voh_range(v)) {
    if (mesh.is_boundary(h)) continue;
    const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
    const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    const Vec3 dc = (x + b + c) / 3.0 - x;
    const double w = dc.norm();
    sum += w * dc;
    wsum += w;
  }
  return wsum > 0 ? Vec3(sum / wsum) : Vec3::Zero();
}

SmoothingResult smoothing_step(TriMesh& mesh, const fitting::Reconstruction* surface, int threads,
                               const std::vector<char>* locked, bool guard_folds) {
  const int64_t nv = static_cast<int64_t>(mesh.n_vertices());
  const auto free = optimize::free_vertices(mesh, locked);
  std::vector<Vec3> normals;
  if (!surface) normals = optimize::area_weighted_normals(mesh);
  std::vector<Vec3> y(nv);
  parallel_for(nv, threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const VertexHandle v(static_cast<int>(i));
      y[i] = mesh.point(v);
      if (!free[i]) continue;
      const Vec3 n = surface ? surface->normal(v) : normals[i];
      Vec3 d = laplacian_displacement(mesh, v);
      d -= d.dot(n) * n;
      if (!(d.squaredNorm() > 0)) continue;
      const Vec3 p = y[i] + d;
      const Vec3 q = surface ? surface->project(v, p) : p;
      if (q.allFinite()) y[i] = q;
    }
  });
  if (guard_folds) {
    // Triangles folded before the sweep may move freely (unfolding must stay possible);
    // any other triangle whose normal turns by more than 90 degrees, or that becomes folded
    // in the sense of quality::folded_faces (normal against its neighbours'), puts its
    // vertices back [ours]. Repeated until no new fold is left; resets only restore old
    // positions, so this terminates.
    const auto folded_before = quality::folded_faces(mesh, threads);
    auto reset_face = [&](FaceHandle f) {
      bool any = false;
      for (auto v : mesh.fv_range(f))
        if (y[v.idx()] != mesh.point(v)) y[v.idx()] = mesh.point(v), any = true;
      return any;
    };
    for (bool changed = true; changed;) {
      changed = false;
      for (auto f : mesh.faces()) {
        if (folded_before[f.idx()]) continue;
        auto it = mesh.cfv_iter(f);
        const int a = (*it).idx(), b = (*++it).idx(), c = (*++it).idx();
        const auto pa = mesh.point(VertexHandle(a)), pb = mesh.point(VertexHandle(b)),
                   pc = mesh.point(VertexHandle(c));
        const Vec3 n_old = (pb - pa).cross(pc - pa);
        const Vec3 n_new = (y[b] - y[a]).cross(y[c] - y[a]);
        if (n_new.dot(n_old) > 0) continue;
        changed |= reset_face(f);
      }
      if (changed) continue;
      // Fold flags at the new positions, computed in place (a copy of the mesh cost more
      // than the flags on a large one); the old positions go back right after.
      std::vector<Vec3> old(static_cast<size_t>(nv));
      for (auto v : mesh.vertices()) old[v.idx()] = mesh.point(v), mesh.set_point(v, y[v.idx()]);
      const auto folded_after = quality::folded_faces(mesh, threads);
      for (auto v : mesh.vertices()) mesh.set_point(v, old[v.idx()]);
      for (auto f : mesh.faces()) {
        if (!folded_after[f.idx()] || folded_before[f.idx()]) continue;
        if (reset_face(f)) {
          changed = true;
          continue;
        }
        // f itself did not move: its neighbourhood folded it; restore the faces that share
        // a vertex with f.
        for (auto v : mesh.fv_range(f))
          for (auto w : mesh.vv_range(v))
            if (y[w.idx()] != mesh.point(w)) y[w.idx()] = mesh.point(w), changed = true;
      }
    }
  }
  SmoothingResult r;
  for (auto v : mesh.vertices()) {
    const double dist = (y[v.idx()] - mesh.point(v)).norm();
    if (dist == 0) continue;
    ++r.moved;
    r.max_displacement = std::max(r.max_displacement, dist);
    mesh.set_point(v, y[v.idx()]);
  }
  return r;
}

}  // namespace remesh::optimize

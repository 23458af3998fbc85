#include "core/untangle/untangle.h"

#include <algorithm>
#include <cmath>

#include "core/optimize/optimize.h"
#include "core/optimize/parallel.h"
#include "core/optimize/variational_step.h"
#include "core/quality/quality.h"

namespace remesh::untangle {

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

SmoothingResult smoothing_step(TriMesh& mesh, const optimize::StepSurface& surface, int threads,
                               const std::vector<char>* locked, bool guard_folds) {
  const int64_t nv = static_cast<int64_t>(mesh.n_vertices());
  const auto free = optimize::free_vertices(mesh, locked);
  std::vector<Vec3> normals;
  if (!surface.normal) normals = optimize::area_weighted_normals(mesh);
  std::vector<Vec3> y(nv);
  optimize::parallel_for(nv, threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const VertexHandle v(static_cast<int>(i));
      y[i] = mesh.point(v);
      if (!free[i]) continue;
      const Vec3 n = surface.normal ? surface.normal(v) : normals[i];
      Vec3 d = laplacian_displacement(mesh, v);
      d -= d.dot(n) * n;
      if (!(d.squaredNorm() > 0)) continue;
      const Vec3 p = y[i] + d;
      const Vec3 q = surface.project ? surface.project(v, p) : p;
      if (q.allFinite()) y[i] = q;
    }
  });
  if (guard_folds) {
    // Triangles folded before the sweep may move freely (unfolding must stay possible);
    // any other triangle whose normal turns by more than 90 degrees, or that becomes folded
    // in the sense of quality::folded_faces (normal against its neighbours'), puts its
    // vertices back [ours]. Repeated until no new fold is left; resets only restore old
    // positions, so this terminates.
    const auto folded_before = quality::folded_faces(mesh);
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
      TriMesh moved = mesh;
      for (auto v : moved.vertices()) moved.set_point(v, y[v.idx()]);
      const auto folded_after = quality::folded_faces(moved);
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

UntangleIterationResult untangle_iteration(TriMesh& mesh, const UntangleOptions& options) {
  UntangleIterationResult r;
  r.valence_flips =
      ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::valence, .policy = options.flip_policy})
          .flips;
  if (options.surface_factory) {
    const auto owned = options.surface_factory(mesh);
    r.smoothing = smoothing_step(mesh, owned.surface, options.threads, options.locked);
  } else if (options.fixed_reference) {
    optimize::FixedReference fixed(*options.fixed_reference, mesh);
    r.smoothing = smoothing_step(mesh, fixed.surface(options.projection), options.threads,
                                 options.locked);
  } else {
    auto fit = options.fit;
    fit.threads = options.threads;
    const fitting::SurfaceFitter fitter(mesh, fit);
    r.smoothing = smoothing_step(mesh, optimize::make_step_surface(fitter, options.projection),
                                 options.threads, options.locked);
  }
  r.angle_flips =
      ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::angle, .policy = options.flip_policy})
          .flips;
  r.folded = quality::count_folded(mesh);
  r.min_angle_deg = quality::min_angle(mesh) * 180.0 / M_PI;
  r.done = r.folded == 0 && r.min_angle_deg > options.min_angle_deg;
  return r;
}

UntangleResult untangle(TriMesh& mesh, const UntangleOptions& options,
                        const std::function<void(int, const UntangleIterationResult&)>& on_iteration) {
  UntangleResult r;
  r.folded_before = quality::count_folded(mesh);
  r.min_angle_before_deg = quality::min_angle(mesh) * 180.0 / M_PI;
  r.folded_after = r.folded_before;
  r.min_angle_after_deg = r.min_angle_before_deg;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const auto ir = untangle_iteration(mesh, options);
    r.iterations = it;
    r.folded_after = ir.folded;
    r.min_angle_after_deg = ir.min_angle_deg;
    if (on_iteration) on_iteration(it, ir);
    if (ir.done) {
      r.success = true;
      break;
    }
  }
  return r;
}

}  // namespace remesh::untangle

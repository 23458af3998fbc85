#include "core/optimize/step_surface.h"

#include <cmath>

#include "core/fitting/surface_fitter.h"

namespace remesh::optimize {

StepSurface make_step_surface(const fitting::SurfaceFitter& fitter, ProjectionKind kind) {
  StepSurface s;
  const auto* f = &fitter;
  s.normal = [f](VertexHandle v) { return f->normal(v); };
  switch (kind) {
    case ProjectionKind::walf:
      s.project = [f](VertexHandle v, const Vec3& p) { return f->project(v, p); };
      break;
    case ProjectionKind::linear:
      s.project = [f](VertexHandle v, const Vec3& p) { return f->project_linear(v, p); };
      break;
    case ProjectionKind::none:
      break;
  }
  return s;
}

std::vector<Vec3> area_weighted_normals(const TriMesh& mesh) {
  std::vector<Vec3> n(mesh.n_vertices(), Vec3::Zero());
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const auto a = *it, b = *++it, c = *++it;
    const Vec3 nf = (mesh.point(b) - mesh.point(a)).cross(mesh.point(c) - mesh.point(a));
    n[a.idx()] += nf;
    n[b.idx()] += nf;
    n[c.idx()] += nf;
  }
  for (auto& x : n) {
    const double l = x.norm();
    x = l > 0 ? Vec3(x / l) : Vec3(0, 0, 1);
  }
  return n;
}

void tangent_frame(const Vec3& w, Vec3& t1, Vec3& t2) {
  const Vec3 e = (std::abs(w.x()) > std::abs(w.y()) && std::abs(w.x()) > std::abs(w.z()))
                     ? Vec3(0, 1, 0)
                     : Vec3(1, 0, 0);
  t1 = (e - e.dot(w) * w).normalized();
  t2 = w.cross(t1);
}

}  // namespace remesh::optimize

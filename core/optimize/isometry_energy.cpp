#include "core/optimize/isometry_energy.h"

#include <cmath>
#include <limits>

#include "core/quality/quality.h"

namespace remesh::optimize {
namespace {
const double kOmega = 1.0 / std::sqrt(3.0);
}  // namespace

VertexEnergy vertex_energy(const Vec3& x1, const Vec3& x2, const Vec3& x3) {
  VertexEnergy r;
  const Vec3 e12 = x2 - x1, e23 = x3 - x2, e31 = x1 - x3;
  const double s = e12.squaredNorm() + e23.squaredNorm() + e31.squaredNorm();
  const Vec3 nn = e12.cross(e23);
  const double a = nn.norm();
  if (!(a > 0) || !std::isfinite(a)) return r;
  const Vec3 n = nn / a;
  const Vec3 a1 = n.cross(e23);             // gradient of A w.r.t. x1
  const Vec3 grad_s = 2.0 * (e31 - e12);    // gradient of S w.r.t. x1
  const Vec3 ghat = grad_s / a - (s / (a * a)) * a1;
  r.energy = kOmega * s / a;
  r.gradient = kOmega * ghat;
  r.hessian = kOmega * ((4.0 / a) * Mat3::Identity() - (ghat * a1.transpose() + a1 * ghat.transpose()) / a -
                        (s * e23.squaredNorm() / (a * a * a)) * (n * n.transpose()));
  r.valid = true;
  return r;
}

double total_energy(const TriMesh& mesh) {
  double e = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const Vec3& a = mesh.point(*it);
    const Vec3& b = mesh.point(*++it);
    const Vec3& c = mesh.point(*++it);
    e += quality::triangle_energy(a, b, c);
  }
  return e;
}

VertexDerivatives assemble_vertex(const TriMesh& mesh, VertexHandle v) {
  VertexDerivatives d;
  const Vec3& x = mesh.point(v);
  for (auto h : mesh.voh_range(v)) {
    if (mesh.is_boundary(h)) continue;  // no face on this side
    const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
    const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    const auto t = vertex_energy(x, b, c);
    if (!t.valid) {
      d.valid = false;
      continue;
    }
    d.gradient += t.gradient;
    d.hessian += t.hessian;
  }
  return d;
}

}  // namespace remesh::optimize

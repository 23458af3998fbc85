#include "remesh_loop_support.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace remesh::test_support {
namespace {

struct Quad {
  VertexHandle a, b, c, d;
};

Quad quad_of(const TriMesh& mesh, EdgeHandle e) {
  const HalfedgeHandle h = mesh.halfedge_handle(e, 0), o = mesh.opposite_halfedge_handle(h);
  return {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h),
          mesh.to_vertex_handle(mesh.next_halfedge_handle(h)),
          mesh.to_vertex_handle(mesh.next_halfedge_handle(o))};
}

Vec3 tri_normal(const Vec3& a, const Vec3& b, const Vec3& c) { return (b - a).cross(c - a); }

double angle_at(const Vec3& apex, const Vec3& p, const Vec3& q) {
  const Vec3 u = p - apex, v = q - apex;
  return std::atan2(u.cross(v).norm(), u.dot(v));
}

bool flip_valid(TriMesh& mesh, EdgeHandle e) {
  if (mesh.is_boundary(e) || !mesh.is_flip_ok(e)) return false;
  const Quad q = quad_of(mesh, e);
  if (mesh.valence(q.a) <= 3 || mesh.valence(q.b) <= 3) return false;
  const Vec3 &xa = mesh.point(q.a), &xb = mesh.point(q.b), &xc = mesh.point(q.c),
             &xd = mesh.point(q.d);
  const Vec3 nbar = (tri_normal(xa, xb, xc).normalized() + tri_normal(xb, xa, xd).normalized())
                        .normalized();
  const double min_area = 1e-12 * (xb - xa).squaredNorm();
  const Vec3 n1 = tri_normal(xc, xd, xb), n2 = tri_normal(xd, xc, xa);
  if (!(n1.dot(nbar) > min_area) || !(n2.dot(nbar) > min_area)) return false;
  // Strict convexity in the plane normal to nbar: a and b on opposite sides of cd and
  // c and d on opposite sides of ab.
  auto side = [&](const Vec3& p0, const Vec3& p1, const Vec3& x) {
    return (p1 - p0).cross(x - p0).dot(nbar);
  };
  return side(xc, xd, xa) * side(xc, xd, xb) < 0 && side(xa, xb, xc) * side(xa, xb, xd) < 0;
}

template <class Criterion>
int flip_loop(TriMesh& mesh, Criterion improves) {
  int total = 0;
  for (int pass = 0; pass < 50; ++pass) {
    int n = 0;
    for (EdgeHandle e : mesh.edges()) {
      if (flip_valid(mesh, e) && improves(e)) {
        mesh.flip(e);
        ++n;
      }
    }
    total += n;
    if (n == 0) break;
  }
  return total;
}

}  // namespace

int delaunay_flips(TriMesh& mesh) {
  return flip_loop(mesh, [&](EdgeHandle e) {
    const Quad q = quad_of(mesh, e);
    const Vec3 &xa = mesh.point(q.a), &xb = mesh.point(q.b), &xc = mesh.point(q.c),
               &xd = mesh.point(q.d);
    const double before = angle_at(xc, xa, xb) + angle_at(xd, xa, xb);
    const double after = angle_at(xa, xc, xd) + angle_at(xb, xc, xd);
    return after < before - 1e-12;
  });
}

int valence_flips(TriMesh& mesh) {
  return flip_loop(mesh, [&](EdgeHandle e) {
    const Quad q = quad_of(mesh, e);
    auto dev = [&](VertexHandle v, int delta) {
      const int target = mesh.is_boundary(v) ? 4 : 6;
      const double x = static_cast<int>(mesh.valence(v)) + delta - target;
      return x * x;
    };
    const double before = dev(q.a, 0) + dev(q.b, 0) + dev(q.c, 0) + dev(q.d, 0);
    const double after = dev(q.a, -1) + dev(q.b, -1) + dev(q.c, 1) + dev(q.d, 1);
    return after < before;
  });
}

int smooth_step(TriMesh& mesh, const fitting::Reconstruction& surface) {
  const size_t nv = mesh.n_vertices();
  std::vector<Vec3> target(nv);
  std::vector<char> moving(nv, 0);
  for (VertexHandle v : mesh.vertices()) {
    target[v.idx()] = mesh.point(v);
    if (mesh.is_boundary(v)) continue;
    Vec3 c = Vec3::Zero();
    double wsum = 0;
    for (FaceHandle f : mesh.vf_range(v)) {
      Vec3 cen = Vec3::Zero();
      std::array<Vec3, 3> x;
      int i = 0;
      for (VertexHandle w : mesh.fv_range(f)) cen += (x[i++] = mesh.point(w));
      const double area = tri_normal(x[0], x[1], x[2]).norm();
      c += area * cen / 3.0;
      wsum += area;
    }
    if (!(wsum > 0)) continue;
    Vec3 d = c / wsum - mesh.point(v);
    const Vec3 n = surface.normal(v);
    d -= d.dot(n) * n;
    target[v.idx()] = mesh.point(v) + d;
    moving[v.idx()] = 1;
  }
  std::vector<Vec3> old(nv);
  for (VertexHandle v : mesh.vertices()) old[v.idx()] = mesh.point(v);
  std::vector<double> alpha(nv, 1.0);
  std::vector<Vec3> fnormal(mesh.n_faces());
  for (FaceHandle f : mesh.faces()) fnormal[f.idx()] = mesh.calc_face_normal(f);
  for (int round = 0; round < 4; ++round) {
    for (VertexHandle v : mesh.vertices()) {
      if (!moving[v.idx()]) continue;
      const Vec3 p = old[v.idx()] + alpha[v.idx()] * (target[v.idx()] - old[v.idx()]);
      mesh.set_point(v, alpha[v.idx()] > 0 ? surface.project(v, p) : old[v.idx()]);
    }
    bool bad = false;
    for (FaceHandle f : mesh.faces()) {
      const Vec3 n = mesh.calc_face_normal(f);
      if (n.dot(fnormal[f.idx()]) > 0.5) continue;  // at most 60 degrees of turn
      bad = true;
      for (VertexHandle w : mesh.fv_range(f))
        alpha[w.idx()] = round == 2 ? 0.0 : 0.5 * alpha[w.idx()];
    }
    if (!bad) break;
    if (round == 3)
      for (VertexHandle v : mesh.vertices())  // give up on the remaining offenders
        for (FaceHandle f : mesh.vf_range(v))
          if (mesh.calc_face_normal(f).dot(fnormal[f.idx()]) <= 0.5) mesh.set_point(v, old[v.idx()]);
  }
  int moved = 0;
  for (VertexHandle v : mesh.vertices()) moved += moving[v.idx()] && alpha[v.idx()] > 0;
  return moved;
}

void remesh_loop(TriMesh& mesh, const LoopOptions& o) {
  const int degree = o.reconstruction == fitting::ReconstructionKind::linear ? 2 : o.degree;
  const fitting::ReconstructionFactory factory =
      o.factory ? o.factory
                : fitting::reconstruction_factory(o.reconstruction, {.degree = degree});
  for (int it = 0; it < o.iterations; ++it) {
    adapt::adapt(mesh, {.h = o.h, .degree = o.degree, .short_abs = o.short_abs_rel * o.h},
                 factory);
    valence_flips(mesh);
    for (int s = 0; s < o.smooth_steps; ++s) {
      const auto surface = factory(mesh);
      smooth_step(mesh, *surface);
      delaunay_flips(mesh);
    }
  }
}

}  // namespace remesh::test_support

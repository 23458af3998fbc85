#include "core/fitting/walton.h"

#include <cmath>
#include <stdexcept>
#include <utility>

namespace remesh::fitting {
namespace {

using Bary = Eigen::Vector3d;

std::array<VertexHandle, 3> face_vertices(const TriMesh& mesh, FaceHandle f) {
  std::array<VertexHandle, 3> v;
  int i = 0;
  for (VertexHandle vh : mesh.fv_range(f)) v[i++] = vh;
  return v;
}

Vec3 eval_cubic(const std::array<Vec3, 4>& b, double t) {
  const double s = 1.0 - t;
  return s * s * s * b[0] + 3.0 * s * s * t * b[1] + 3.0 * s * t * t * b[2] + t * t * t * b[3];
}

double factorial(int n) {
  double r = 1;
  for (int i = 2; i <= n; ++i) r *= i;
  return r;
}

// sum over i+j+k = n of n!/(i!j!k!) l0^i l1^j l2^k P(i+di, j+dj, k+dk)
Vec3 bernstein_sum(const std::array<Vec3, 15>& p, const Bary& l, int n, int di, int dj, int dk) {
  Vec3 s = Vec3::Zero();
  for (int i = n; i >= 0; --i) {
    for (int j = n - i; j >= 0; --j) {
      const int k = n - i - j;
      const double c = factorial(n) / (factorial(i) * factorial(j) * factorial(k)) *
                       std::pow(l[0], i) * std::pow(l[1], j) * std::pow(l[2], k);
      s += c * p[WaltonSurface::quartic_index(i + di, j + dj)];
      (void)dk;
    }
  }
  return s;
}

}  // namespace

std::array<Vec3, 4> walton_boundary_cubic(const Vec3& pa, const Vec3& pb, const Vec3& na,
                                          const Vec3& nb) {
  const Vec3 v = pb - pa;
  const double delta = v.norm();
  const Vec3 gamma = v / delta;
  const double alpha = na.dot(nb);
  const double a0 = na.dot(gamma);
  const double a1 = nb.dot(gamma);
  const double denom = 4.0 - alpha * alpha;
  const double rho = 6.0 * (2.0 * a0 + alpha * a1) / denom;
  const double sigma = 6.0 * (2.0 * a1 + alpha * a0) / denom;
  return {pa, pa + delta * (6.0 * gamma - 2.0 * rho * na + sigma * nb) / 18.0,
          pb - delta * (6.0 * gamma + rho * na - 2.0 * sigma * nb) / 18.0, pb};
}

std::vector<Vec3> max_weighted_normals(const TriMesh& mesh) {
  std::vector<Vec3> n(mesh.n_vertices(), Vec3::Zero());
  for (FaceHandle f : mesh.faces()) {
    std::array<VertexHandle, 3> v;
    int i = 0;
    for (VertexHandle vh : mesh.fv_range(f)) v[i++] = vh;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e1 = mesh.point(v[(k + 1) % 3]) - mesh.point(v[k]);
      const Vec3 e2 = mesh.point(v[(k + 2) % 3]) - mesh.point(v[k]);
      const double w = e1.squaredNorm() * e2.squaredNorm();
      if (w > 0) n[v[k].idx()] += e1.cross(e2) / w;
    }
  }
  for (Vec3& x : n)
    if (const double l = x.norm(); l > 0) x /= l;
  return n;
}

WaltonSurface::WaltonSurface(std::shared_ptr<const fitting::SurfaceFitter> fitter,
                             WaltonNormals normals)
    : mesh_(fitter, &fitter->mesh()), fitter_(std::move(fitter)) {
  if (normals == WaltonNormals::mesh) {
    normals_ = max_weighted_normals(*mesh_);
    return;
  }
  normals_.resize(mesh_->n_vertices());
  for (VertexHandle v : mesh_->vertices()) normals_[v.idx()] = fitter_->normal(v);
}

WaltonSurface::WaltonSurface(const TriMesh& mesh, std::vector<Vec3> normals,
                             std::shared_ptr<const fitting::SurfaceFitter> locator)
    : mesh_(std::make_shared<const TriMesh>(mesh)),
      normals_(std::move(normals)),
      fitter_(std::move(locator)) {
  if (normals_.size() != mesh_->n_vertices())
    throw std::invalid_argument("WaltonSurface: one normal per vertex required");
}

std::array<Vec3, 4> WaltonSurface::edge_cubic(VertexHandle a, VertexHandle b) const {
  // Canonical direction (lower id first) so both triangles of the edge agree bitwise.
  const bool forward = a.idx() < b.idx();
  const VertexHandle lo = forward ? a : b, hi = forward ? b : a;
  auto c = walton_boundary_cubic(mesh_->point(lo), mesh_->point(hi), normals_[lo.idx()],
                                 normals_[hi.idx()]);
  if (!forward) {
    std::swap(c[0], c[3]);
    std::swap(c[1], c[2]);
  }
  return c;
}

Vec3 WaltonSurface::evaluate_edge(VertexHandle a, VertexHandle b, double t) const {
  if (a.idx() < b.idx()) return eval_cubic(edge_cubic(a, b), t);
  return eval_cubic(edge_cubic(b, a), 1.0 - t);
}

std::array<Vec3, 15> WaltonSurface::control_points(FaceHandle f, const Bary& l) const {
  const auto v = face_vertices(*mesh_, f);
  std::array<Vec3, 15> p;
  std::array<std::array<Vec3, 4>, 3> b;  // boundary cubic of directed edge e: v[e] -> v[e+1]
  std::array<std::array<Vec3, 5>, 3> q;  // its degree elevation
  for (int e = 0; e < 3; ++e) {
    b[e] = edge_cubic(v[e], v[(e + 1) % 3]);
    const auto& c = b[e];
    q[e] = {c[0], (c[0] + 3.0 * c[1]) / 4.0, (c[1] + c[2]) / 2.0, (3.0 * c[2] + c[3]) / 4.0, c[3]};
  }
  for (int m = 0; m <= 4; ++m) {
    p[quartic_index(4 - m, m)] = q[0][m];  // edge 0 -> 1 (l2 = 0)
    p[quartic_index(0, 4 - m)] = q[1][m];  // edge 1 -> 2 (l0 = 0)
    p[quartic_index(m, 0)] = q[2][m];      // edge 2 -> 0 (l1 = 0)
  }
  // Interior candidates: g[e][0] near v[e] (G_a), g[e][1] near v[e+1] (G_b).
  std::array<std::array<Vec3, 2>, 3> g;
  for (int e = 0; e < 3; ++e) {
    const Vec3& pa = mesh_->point(v[e]);
    const Vec3& pb = mesh_->point(v[(e + 1) % 3]);
    const Vec3& na = normals_[v[e].idx()];
    const Vec3& nb = normals_[v[(e + 1) % 3].idx()];
    const Vec3 l_prev = q[(e + 2) % 3][3];
    const Vec3 l_next = q[(e + 1) % 3][1];
    const auto& c = b[e];
    const Vec3 w0 = c[1] - c[0], w1 = c[2] - c[1], w2 = c[3] - c[2];
    const Vec3 d0 = l_prev - (pa + q[e][1]) / 2.0;
    const Vec3 d3 = l_next - (pb + q[e][3]) / 2.0;
    const Vec3 a0 = na.cross(w0.normalized());
    const Vec3 a2 = nb.cross(w2.normalized());
    const Vec3 a1 = (a0 + a2).normalized();
    const double lam0 = d0.dot(w0) / w0.squaredNorm();
    const double lam1 = d3.dot(w2) / w2.squaredNorm();
    const double mu0 = d0.dot(a0);
    const double mu1 = d3.dot(a2);
    g[e][0] = (q[e][1] + q[e][2]) / 2.0 + (2.0 * lam0 * w1 + lam1 * w0) / 3.0 +
              (2.0 * mu0 * a1 + mu1 * a0) / 3.0;
    g[e][1] = (q[e][2] + q[e][3]) / 2.0 + (lam0 * w2 + 2.0 * lam1 * w1) / 3.0 +
              (mu0 * a2 + 2.0 * mu1 * a1) / 3.0;
  }
  // Gregory blend for corner i: candidates from edge i (where l_{i+2} = 0, G_a) and from
  // edge i-1 (where l_{i+1} = 0, G_b): (l_{i+2} G^{l_{i+1}=0} + l_{i+1} G^{l_{i+2}=0}) / (..).
  const std::array<int, 3> interior = {quartic_index(2, 1), quartic_index(1, 2),
                                       quartic_index(1, 1)};
  for (int i = 0; i < 3; ++i) {
    const Vec3& g_here = g[i][0];           // on edge i (l_{i+2} = 0)
    const Vec3& g_prev = g[(i + 2) % 3][1];  // on edge i-1 (l_{i+1} = 0)
    const double lj = l[(i + 1) % 3], lk = l[(i + 2) % 3];
    p[interior[i]] = (lj + lk > 0.0) ? ((lk * g_prev + lj * g_here) / (lj + lk)).eval() : g_here;
  }
  return p;
}

Vec3 WaltonSurface::evaluate(FaceHandle f, const Bary& l) const {
  const auto v = face_vertices(*mesh_, f);
  for (int e = 0; e < 3; ++e) {  // on edge e (v[e] -> v[e+1]) the barycentric l[e+2] is 0
    if (l[(e + 2) % 3] <= 0.0) {
      const double t = l[(e + 1) % 3] / (l[e] + l[(e + 1) % 3]);
      return evaluate_edge(v[e], v[(e + 1) % 3], t);
    }
  }
  return bernstein_sum(control_points(f, l), l, 4, 0, 0, 0);
}

PatchPoint WaltonSurface::evaluate_derivatives(FaceHandle f, const Bary& l) const {
  const auto p = control_points(f, l);
  PatchPoint out;
  out.x = bernstein_sum(p, l, 4, 0, 0, 0);
  const Vec3 dl0 = 4.0 * bernstein_sum(p, l, 3, 1, 0, 0);
  const Vec3 dl1 = 4.0 * bernstein_sum(p, l, 3, 0, 1, 0);
  const Vec3 dl2 = 4.0 * bernstein_sum(p, l, 3, 0, 0, 1);
  out.d2 = dl1 - dl0;
  out.d3 = dl2 - dl0;
  return out;
}

Vec3 WaltonSurface::project(VertexHandle near, const Vec3& p) const {
  if (!fitter_) throw std::logic_error("WaltonSurface::project: no locator fitter given");
  const fitting::Location loc = fitter_->locate(near, p);
  return evaluate(loc.face, loc.bary);
}

}  // namespace remesh::fitting

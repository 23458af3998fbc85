#include "core/optimize/variational_step.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "core/geometry/frame.h"
#include "core/optimize/isometry_energy.h"
#include "core/util/parallel.h"

namespace remesh::optimize {
namespace {

std::vector<Vec3> face_normals(const TriMesh& mesh, const std::vector<Vec3>& x) {
  std::vector<Vec3> n(mesh.n_faces());
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const int a = (*it).idx(), b = (*++it).idx(), c = (*++it).idx();
    n[f.idx()] = (x[b] - x[a]).cross(x[c] - x[a]);
  }
  return n;
}

}  // namespace

std::vector<char> free_vertices(const TriMesh& mesh, const std::vector<char>* locked) {
  std::vector<char> free(mesh.n_vertices(), 0);
  for (auto v : mesh.vertices())
    free[v.idx()] = !mesh.is_boundary(v) && !mesh.is_isolated(v) &&
                    !(locked && static_cast<size_t>(v.idx()) < locked->size() &&
                      (*locked)[v.idx()]);
  return free;
}

Vec3 newton_direction(const TriMesh& mesh, VertexHandle v, const Vec3& normal) {
  const auto der = assemble_vertex(mesh, v);
  if (!der.valid) return Vec3::Zero();
  Vec3 t1, t2;
  tangent_frame(normal, t1, t2);
  Eigen::Matrix<double, 3, 2> t;
  t.col(0) = t1;
  t.col(1) = t2;
  const Eigen::Matrix2d h2 = t.transpose() * der.hessian * t;
  const Eigen::Vector2d g2 = t.transpose() * der.gradient;
  Eigen::LLT<Eigen::Matrix2d> llt(h2);
  if (llt.info() != Eigen::Success) return Vec3::Zero();
  const Eigen::Vector2d step = -llt.solve(g2);
  if (!step.allFinite()) return Vec3::Zero();
  return t * step;
}

StepResult variational_step(TriMesh& mesh, const fitting::Reconstruction* surface,
                            const StepOptions& options) {
  StepResult r;
  const int64_t nv = static_cast<int64_t>(mesh.n_vertices());
  const auto free = free_vertices(mesh, options.locked);
  r.energy_before = total_energy(mesh);
  std::vector<Vec3> x(nv);
  for (auto v : mesh.vertices()) x[v.idx()] = mesh.point(v);
  std::vector<Vec3> normals;
  if (!surface) normals = area_weighted_normals(mesh);

  // Newton directions from the old positions (block Jacobi, §4.7).
  std::vector<Vec3> d(nv, Vec3::Zero());
  parallel_for(nv, options.threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      if (!free[i]) continue;
      const VertexHandle v(static_cast<int>(i));
      const Vec3 n = surface ? surface->normal(v) : normals[i];
      d[i] = newton_direction(mesh, v, n);
    }
  });

  // Relaxation factors (§4.6 steps 1-2).
  std::vector<double> alpha;
  auto scaling = options.scaling;
  scaling.threads = options.threads;
  r.scaling = scale_displacements(mesh, d, alpha, scaling);

  // Projection (§4.6 step 3).
  std::vector<Vec3> y = x;
  auto place = [&](int64_t i) {
    const VertexHandle v(static_cast<int>(i));
    const Vec3 p = x[i] + alpha[i] * d[i];
    y[i] = (surface && alpha[i] > 0) ? surface->project(v, p) : p;
    if (!y[i].allFinite()) y[i] = x[i], alpha[i] = 0;
  };
  parallel_for(nv, options.threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i)
      if (alpha[i] > 0) place(i);
  });

  // Post-check and backtracking (§4.6 step 4).
  const auto n_old = face_normals(mesh, x);
  auto violating = [&](FaceHandle f) {
    auto it = mesh.cfv_iter(f);
    const int a = (*it).idx(), b = (*++it).idx(), c = (*++it).idx();
    if (alpha[a] == 0 && alpha[b] == 0 && alpha[c] == 0 && y[a] == x[a] && y[b] == x[b] &&
        y[c] == x[c])
      return false;
    const Vec3 nn = (y[b] - y[a]).cross(y[c] - y[a]);
    const Vec3& no = n_old[f.idx()];
    return !(nn.dot(no) > 0) || nn.norm() < options.min_area_ratio * no.norm();
  };
  std::vector<char> mark(nv, 0);
  for (int round = 0;; ++round) {
    std::fill(mark.begin(), mark.end(), 0);
    bool any = false;
    for (auto f : mesh.faces()) {
      if (!violating(f)) continue;
      any = true;
      for (auto v : mesh.fv_range(f)) mark[v.idx()] = 1;
    }
    if (!any) break;
    if (round >= options.max_backtrack_rounds) {
      // Give up on the remaining violations: those vertices stay where they were.
      for (int64_t i = 0; i < nv; ++i)
        if (mark[i] && (alpha[i] > 0 || y[i] != x[i])) alpha[i] = 0, y[i] = x[i], ++r.reset;
      continue;  // re-check: resetting can only leave fully old triangles
    }
    ++r.backtrack_rounds;
    std::vector<int64_t> redo;
    for (int64_t i = 0; i < nv; ++i)
      if (mark[i] && alpha[i] > 0) alpha[i] *= 0.5, redo.push_back(i), ++r.backtracked;
    parallel_for(static_cast<int64_t>(redo.size()), options.threads, [&](int64_t b, int64_t e) {
      for (int64_t k = b; k < e; ++k) place(redo[k]);
    });
  }

  for (int64_t i = 0; i < nv; ++i) {
    if (y[i] == x[i]) continue;
    ++r.moved;
    r.max_displacement = std::max(r.max_displacement, (y[i] - x[i]).norm());
    mesh.set_point(VertexHandle(static_cast<int>(i)), y[i]);
  }
  r.energy_after = total_energy(mesh);
  return r;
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
  const geometry::Frame fr = geometry::tangent_frame(w);
  t1 = fr.t1;
  t2 = fr.t2;
}

}  // namespace remesh::optimize

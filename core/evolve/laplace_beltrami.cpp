#include "core/evolve/laplace_beltrami.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>
#include <vector>

#include "core/fitting/local_fit.h"
#include "core/util/parallel.h"
#include "core/fitting/stencil.h"

namespace remesh::evolve {

namespace {

using fitting::kMaxCoeffs;
using fitting::kMaxRows;
using fitting::kMaxStencil;

// Per-thread scratch.
struct RowContext {
  explicit RowContext(const fitting::MeshAdjacency& adj) : stencil_builder(adj) {
    stencil.reserve(kMaxStencil);
  }
  fitting::StencilBuilder stencil_builder;
  std::vector<int> stencil;
  double u[kMaxRows], v[kMaxRows], g[kMaxRows], w[kMaxRows], alpha[kMaxRows];
  int index[kMaxRows];
};

using Row = std::vector<std::pair<int, double>>;  // (column, coefficient), diagonal included

double cot(const Vec3& a, const Vec3& b) {  // cotangent of the angle between a and b
  const double s = a.cross(b).norm();
  return s > 0 ? a.dot(b) / s : 0.0;
}

// Cotangent row of vertex i from the adjacency (faces in any vertex order).
void cotangent_row(const fitting::MeshAdjacency& adj, const std::vector<Vec3>& pts, int i,
                   Row& row) {
  row.clear();
  double area = 0;
  for (int k = adj.vf_offset[i]; k < adj.vf_offset[i + 1]; ++k) {
    const auto& f = adj.faces[adj.vf[k]];
    int r = 0;
    while (f[r] != i) ++r;
    const int j = f[(r + 1) % 3], l = f[(r + 2) % 3];
    const Vec3 &xi = pts[i], &xj = pts[j], &xl = pts[l];
    area += (xj - xi).cross(xl - xi).norm() / 6.0;
    const double cj = cot(xi - xj, xl - xj);  // angle at j, opposite edge i-l
    const double cl = cot(xi - xl, xj - xl);  // angle at l, opposite edge i-j
    row.emplace_back(l, 0.5 * cj);
    row.emplace_back(j, 0.5 * cl);
  }
  if (!(area > 0)) {
    row.clear();
    row.emplace_back(i, 0.0);
    return;
  }
  std::sort(row.begin(), row.end());
  Row merged;
  double diag = 0;
  for (const auto& [c, val] : row) {
    if (!merged.empty() && merged.back().first == c)
      merged.back().second += val / area;
    else
      merged.emplace_back(c, val / area);
    diag -= val / area;
  }
  merged.emplace_back(i, diag);
  row = std::move(merged);
}

SparseOperator assemble(std::vector<Row>& rows, int n) {
  std::vector<Eigen::Triplet<double>> trip;
  size_t total = 0;
  for (const auto& r : rows) total += r.size();
  trip.reserve(total);
  for (int i = 0; i < n; ++i)
    for (const auto& [c, val] : rows[i]) trip.emplace_back(i, c, val);
  SparseOperator L(n, n);
  L.setFromTriplets(trip.begin(), trip.end());
  L.makeCompressed();
  return L;
}

}  // namespace

int gfd_laplace_row(const double* u, const double* v, const double* w, int m, int degree,
                    bool interpolatory, double centre_weight, const double geom[5],
                    bool graph_correction, double* out) {
  thread_local fitting::LocalFit solver;
  double uu[kMaxRows], vv[kMaxRows], ww[kMaxRows], rhs[kMaxRows], c[kMaxCoeffs];
  m = std::clamp(m, 0, kMaxStencil);
  std::fill(out, out + m, 0.0);
  for (int k = 0; k < m; ++k) {
    uu[k] = u[k];
    vv[k] = v[k];
    ww[k] = w[k];
  }
  int rows = m;
  if (!interpolatory) {  // centre row: data phi_i - phi_i = 0
    uu[rows] = vv[rows] = 0;
    ww[rows] = centre_weight;
    ++rows;
  }
  const int deg = solver.factor(uu, vv, ww, rows, degree, interpolatory);
  if (deg < 2) return deg;
  // Functional on the coefficient vector: [., phi_u, phi_v, phi_uu, phi_uv, phi_vv].
  double omega[6] = {0, 0, 0, 1, 0, 1};
  if (graph_correction) {
    const double a = geom[0], b = geom[1];
    const double l2 = 1 + a * a + b * b;
    const double guu = 1 - a * a / l2, guv = -a * b / l2, gvv = 1 - b * b / l2;
    const double kappa = guu * geom[2] + 2 * guv * geom[3] + gvv * geom[4];
    omega[1] = -kappa * a / l2;
    omega[2] = -kappa * b / l2;
    omega[3] = guu;
    omega[4] = 2 * guv;
    omega[5] = gvv;
  }
  std::fill(rhs, rhs + rows, 0.0);
  for (int k = 0; k < m; ++k) {  // column k of the linear map D_i, contracted with omega
    rhs[k] = 1.0;
    solver.solve(rhs, false, c);
    rhs[k] = 0.0;
    double s = 0;
    for (int q = 1; q < 6; ++q) s += omega[q] * c[q];
    out[k] = s;
  }
  return deg;
}

SparseOperator cotangent_laplacian(const TriMesh& mesh) {
  const auto adj = fitting::MeshAdjacency::build(mesh);
  const int n = adj.num_vertices();
  std::vector<Vec3> pts(n);
  for (int i = 0; i < n; ++i) pts[i] = mesh.point(VertexHandle(i));
  std::vector<Row> rows(n);
  for (int i = 0; i < n; ++i) cotangent_row(adj, pts, i, rows[i]);
  return assemble(rows, n);
}

LaplaceBeltramiResult laplace_beltrami(const fitting::SurfaceFitter& fitter,
                                       const LaplaceBeltramiOptions& options) {
  const TriMesh& mesh = fitter.mesh();
  const fitting::FitOptions& fo = fitter.options();
  const auto adj = fitting::MeshAdjacency::build(mesh);
  const int n = adj.num_vertices();
  std::vector<Vec3> pts(n), frame_normals(n);
  for (int i = 0; i < n; ++i) {
    pts[i] = mesh.point(VertexHandle(i));
    frame_normals[i] = fitter.frame_normal(VertexHandle(i));
  }
  const bool interp = fo.mode == fitting::FitMode::interpolatory;
  const double centre_weight = 1.0 / std::pow(1e-2, 0.5 * fo.degree);  // §1.6 at distance 0
  const int threads = resolve_threads(options.threads > 0 ? options.threads : fo.threads);

  std::vector<Row> rows(n);
  std::vector<int> degree(n, 0);
  std::vector<std::unique_ptr<RowContext>> ctx(threads);
  parallel_chunks(n, threads, 256, [&](int begin, int end, int tid) {
    if (!ctx[tid]) ctx[tid] = std::make_unique<RowContext>(adj);
    RowContext& c = *ctx[tid];
    for (int i = begin; i < end; ++i) {
      const fitting::VertexFit& fit = fitter.fit(VertexHandle(i));
      Row& row = rows[i];
      row.clear();
      int deg = 0;
      if (fit.degree_used >= 2) {
        // Same stencil and weights as the geometric fit (§1.3, §1.6).
        c.stencil_builder.build(i, fit.ring, c.stencil, kMaxStencil);
        int m = 0;
        for (int j : c.stencil) {
          const double gamma = frame_normals[j].dot(fit.w);
          if (!(gamma > 0)) continue;
          const Vec3 d = pts[j] - fit.origin;
          c.u[m] = d.dot(fit.t1);
          c.v[m] = d.dot(fit.t2);
          c.g[m] = gamma;
          c.index[m] = j;
          ++m;
        }
        fitting::compute_weights(c.u, c.v, c.g, m, fo.degree, c.w);
        const double geom[5] = {fit.coeffs[1], fit.coeffs[2], fit.coeffs[3], fit.coeffs[4],
                                fit.coeffs[5]};
        deg = gfd_laplace_row(c.u, c.v, c.w, m, fit.degree_used, interp, centre_weight, geom,
                              options.graph_correction, c.alpha);
        if (deg >= 2) {
          double diag = 0;
          for (int k = 0; k < m; ++k) {
            if (c.alpha[k] == 0.0) continue;
            row.emplace_back(c.index[k], c.alpha[k]);
            diag -= c.alpha[k];
          }
          row.emplace_back(i, diag);
        }
      }
      if (deg < 2) cotangent_row(adj, pts, i, row);
      degree[i] = deg;
    }
  });

  LaplaceBeltramiResult res;
  res.L = assemble(rows, n);
  res.stats.rows = n;
  res.stats.nonzeros = res.L.nonZeros();
  int min_deg = fitting::kMaxDegree;
  for (int i = 0; i < n; ++i) {
    if (degree[i] < 2)
      ++res.stats.fallback_rows;
    else
      min_deg = std::min(min_deg, degree[i]);
  }
  res.stats.min_degree = res.stats.fallback_rows == n ? 0 : min_deg;
  return res;
}

LaplaceBeltramiResult laplace_beltrami(const TriMesh& mesh, const fitting::FitOptions& fit,
                                       const LaplaceBeltramiOptions& options) {
  const fitting::SurfaceFitter fitter(mesh, fit);
  return laplace_beltrami(fitter, options);
}

}  // namespace remesh::evolve

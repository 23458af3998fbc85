#include "core/pipeline/measure.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "core/features/features.h"
#include "core/util/parallel.h"
#include "core/quality/quality.h"

namespace remesh::pipeline {

std::array<Vec3, 7> face_samples(const Vec3& a, const Vec3& b, const Vec3& c) {
  return {(a + b + c) / 3,           0.5 * (a + b),           0.5 * (b + c),
          0.5 * (c + a),             (4 * a + b + c) / 6,     (a + 4 * b + c) / 6,
          (a + b + 4 * c) / 6};
}

namespace {

/// Largest distance of the triangles' sample points to a surface, `closest(p)` its closest point.
template <class Closest>
double faceted_distance(const TriMesh& mesh, int threads, const Closest& closest) {
  const int64_t nf = static_cast<int64_t>(mesh.n_faces());
  std::vector<double> d(static_cast<size_t>(nf), 0);
  parallel_for(nf, threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const FaceHandle f(static_cast<int>(i));
      if (mesh.status(f).deleted()) continue;
      auto it = mesh.cfv_iter(f);
      const Vec3 x0 = mesh.point(*it), x1 = mesh.point(*++it), x2 = mesh.point(*++it);
      for (const Vec3& p : face_samples(x0, x1, x2)) {
        const Vec3 q = closest(p);
        if (q.allFinite()) d[static_cast<size_t>(i)] = std::max(d[static_cast<size_t>(i)], (p - q).norm());
      }
    }
  });
  return d.empty() ? 0 : *std::max_element(d.begin(), d.end());
}

}  // namespace

ReferenceMetrics reference_metrics(const TriMesh& mesh, const shapes::ImplicitSurface& reference,
                                   const fitting::SurfaceFitter& fitter) {
  const int64_t nv = static_cast<int64_t>(mesh.n_vertices());
  std::vector<double> dist(nv, 0), nerr(nv, 0), herr(nv, 0), kerr(nv, 0), ferr(nv, 0);
  // A reference with creases: feature vertices are measured against the exact crease curves;
  // their normals and curvatures (one-sided, undefined on the crease) are not compared.
  const bool creased = reference.feature_distance(Vec3::Zero()).has_value();
  parallel_for(nv, fitter.options().threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const VertexHandle v(static_cast<int>(i));
      if (mesh.is_isolated(v)) continue;
      const Vec3& x = mesh.point(v);
      const Vec3 cp = reference.closest_point(x);
      dist[i] = (x - cp).norm();
      if (creased && features::on_feature(mesh, v)) {
        ferr[i] = *reference.feature_distance(x);
        continue;
      }
      const auto d = fitter.differential(v);
      nerr[i] = (d.normal - reference.normal(cp)).norm();
      herr[i] = std::abs(d.H - reference.mean_curvature(cp));
      kerr[i] = std::abs(d.K - reference.gauss_curvature(cp));
    }
  });
  ReferenceMetrics r;
  double s2 = 0;
  for (int64_t i = 0; i < nv; ++i) {
    r.ref_dist_max = std::max(r.ref_dist_max, dist[i]);
    s2 += dist[i] * dist[i];
    r.ref_normal_err_max = std::max(r.ref_normal_err_max, nerr[i]);
    r.ref_mean_curv_err_max = std::max(r.ref_mean_curv_err_max, herr[i]);
    r.ref_gauss_curv_err_max = std::max(r.ref_gauss_curv_err_max, kerr[i]);
    if (creased) r.ref_feature_dist_max = std::max(r.ref_feature_dist_max.value_or(0), ferr[i]);
  }
  r.ref_dist_rms = nv ? std::sqrt(s2 / static_cast<double>(nv)) : 0;
  r.ref_faceted_dist_max = faceted_distance(mesh, fitter.options().threads,
                                            [&](const Vec3& p) { return reference.closest_point(p); });
  return r;
}

IterationMetrics measure(const TriMesh& mesh, const MeasureContext& context,
                         const std::string& stage, int iteration, double elapsed_s,
                         double max_displacement, const fitting::SurfaceFitter* current_fitter) {
  const auto q = quality::quality_report(mesh, context.fit.threads);
  IterationMetrics m;
  m.stage = stage;
  m.iteration = iteration;
  m.vertices = q.vertices;
  m.faces = q.faces;
  m.min_angle_deg = q.min_angle_deg;
  m.max_angle_deg = q.max_angle_deg;
  m.valence_min = q.valence_min;
  m.valence_max = q.valence_max;
  m.folded = q.folded;
  m.feature_edges = features::count_feature_edges(mesh);
  m.energy = q.energy;
  m.max_displacement = max_displacement;
  m.elapsed_s = elapsed_s;
  if (context.input_fitter) {
    const int64_t nv = static_cast<int64_t>(mesh.n_vertices());
    std::vector<double> d(nv, 0);
    parallel_for(nv, context.fit.threads, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) {
        const Vec3& x = mesh.point(VertexHandle(static_cast<int>(i)));
        const Vec3 p = context.input_fitter->project_global(x);
        d[i] = p.allFinite() ? (x - p).norm() : 0;
      }
    });
    double s2 = 0;
    for (double x : d) m.dist_to_input_max = std::max(m.dist_to_input_max, x), s2 += x * x;
    m.dist_to_input_rms = nv ? std::sqrt(s2 / static_cast<double>(nv)) : 0;
  }
  if (context.faceted && context.input_fitter)
    m.faceted_dist_max = faceted_distance(mesh, context.fit.threads, [&](const Vec3& p) {
      return context.input_fitter->project_global(p);
    });
  if (context.reference) {
    std::optional<fitting::SurfaceFitter> own;
    if (!current_fitter) current_fitter = &own.emplace(mesh, context.fit);
    m.ref = reference_metrics(mesh, *context.reference, *current_fitter);
  }
  return m;
}

}  // namespace remesh::pipeline

#include "core/optimize/step_scaling.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "core/util/parallel.h"

namespace remesh::optimize {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Smallest root >= lo of a s^2 + b s + c (coefficients normalized by their max magnitude).
double smallest_root_above(double a, double b, double c, double lo) {
  const double m = std::max({std::abs(a), std::abs(b), std::abs(c)});
  if (!(m > 0)) return kInf;
  a /= m, b /= m, c /= m;
  double r1 = kInf, r2 = kInf;
  if (std::abs(a) < 1e-14) {
    if (std::abs(b) < 1e-14) return kInf;
    r1 = -c / b;
  } else {
    const double disc = b * b - 4 * a * c;
    if (disc < 0) return kInf;
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    r1 = q / a;
    if (q != 0) r2 = c / q;
  }
  double best = kInf;
  for (double r : {r1, r2})
    if (r >= lo && r < best) best = r;
  return best;
}

}  // namespace

double prism_fold_parameter(const Vec3& x1, const Vec3& x2, const Vec3& x3, const Vec3& u1,
                            const Vec3& u2, const Vec3& u3) {
  const Vec3 x21 = x2 - x1, x31 = x3 - x1, u21 = u2 - u1, u31 = u3 - u1;
  const Vec3 c0 = x21.cross(x31);
  const Vec3 c1 = u21.cross(x31) + x21.cross(u31);
  const Vec3 c2 = u21.cross(u31);
  const double cc = c0.dot(c0);
  if (!(cc > 0)) return kInf;
  const double s = smallest_root_above(c0.dot(c2), c0.dot(c1), cc, -1e-4);
  return std::max(s, 0.0);
}

ScalingResult scale_displacements(const TriMesh& mesh, const std::vector<Vec3>& d,
                                  std::vector<double>& alpha, const ScalingOptions& options) {
  const int64_t nv = static_cast<int64_t>(mesh.n_vertices());
  alpha.assign(nv, 0.0);
  // 1. Length cap.
  parallel_for(nv, options.threads, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const VertexHandle v(static_cast<int>(i));
      const double dn = d[i].norm();
      if (!(dn > 0)) continue;
      double lmin = kInf;
      for (auto h : mesh.voh_range(v)) lmin = std::min(lmin, mesh.calc_edge_length(h));
      alpha[i] = std::min(1.0, options.length_cap * lmin / dn);
    }
  });
  // 2. Prism fold test with asynchronous rescaling.
  ScalingResult r;
  const int64_t nf = static_cast<int64_t>(mesh.n_faces());
  std::vector<double> face_alpha(nf, 1.0);
  for (int round = 0; round < options.max_rounds; ++round) {
    std::atomic<bool> any{false};
    parallel_for(nf, options.threads, [&](int64_t b, int64_t e) {
      bool local = false;
      for (int64_t i = b; i < e; ++i) {
        const FaceHandle f(static_cast<int>(i));
        auto it = mesh.cfv_iter(f);
        const int a0 = (*it).idx(), a1 = (*++it).idx(), a2 = (*++it).idx();
        const double s = prism_fold_parameter(
            mesh.point(VertexHandle(a0)), mesh.point(VertexHandle(a1)),
            mesh.point(VertexHandle(a2)), alpha[a0] * d[a0], alpha[a1] * d[a1], alpha[a2] * d[a2]);
        face_alpha[i] = s < 1 ? options.safety * s : 1.0;
        local |= s < 1;
      }
      if (local) any = true;
    });
    if (!any) return r;
    r.rescaled = true;
    ++r.rounds;
    // Per vertex: alpha_v *= min over incident faces of alpha_t (each vertex written by one
    // thread only).
    parallel_for(nv, options.threads, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) {
        if (alpha[i] == 0) continue;
        double m = 1.0;
        for (auto f : mesh.vf_range(VertexHandle(static_cast<int>(i))))
          m = std::min(m, face_alpha[f.idx()]);
        alpha[i] *= m;
      }
    });
  }
  // Check once more after the last rescaling round.
  bool ok = true;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const int a0 = (*it).idx(), a1 = (*++it).idx(), a2 = (*++it).idx();
    const double s = prism_fold_parameter(
        mesh.point(VertexHandle(a0)), mesh.point(VertexHandle(a1)), mesh.point(VertexHandle(a2)),
        alpha[a0] * d[a0], alpha[a1] * d[a1], alpha[a2] * d[a2]);
    if (s < 1) {
      ok = false;
      break;
    }
  }
  if (!ok) {
    r.voided = true;
    std::fill(alpha.begin(), alpha.end(), 0.0);
  }
  return r;
}

}  // namespace remesh::optimize

// SurfaceFitter: locating points on the reconstruction (Newton on the normal field, the 1-ring
// and 2-ring search, the spatial fallback), evaluation and projection (§2.3). The fits
// themselves: surface_fitter.cpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "core/fitting/detail/surface_fitter_impl.h"
#include "core/util/errors.h"

namespace remesh::fitting {

using detail::kTau;

bool SurfaceFitter::Impl::newton(int f, const Vec3& p, double xi[3], double& s) const {
  const auto& t = adj.faces[f];
  const Vec3 &x1 = pts[t[0]], &x2 = pts[t[1]], &x3 = pts[t[2]];
  const Vec3 &n1 = fits[t[0]].w, &n2 = fits[t[1]].w, &n3 = fits[t[2]].w;
  double a = 0, b = 0;  // xi2, xi3
  s = 0;
  for (int it = 0; it < 5; ++it) {
    const double a0 = 1 - a - b;
    const Vec3 y1 = x1 + s * n1, y2 = x2 + s * n2, y3 = x3 + s * n3;
    const Vec3 r = a0 * y1 + a * y2 + b * y3 - p;
    const Vec3 c1 = y2 - y1, c2 = y3 - y1, c3 = a0 * n1 + a * n2 + b * n3;
    const Vec3 c23 = c2.cross(c3), c31 = c3.cross(c1), c12 = c1.cross(c2);
    const double det = c1.dot(c23);
    if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
    // Cramer: delta = -J^-1 r, rows of J^-1 are (c2 x c3, c3 x c1, c1 x c2)/det.
    const double da = -c23.dot(r) / det, db = -c31.dot(r) / det, ds = -c12.dot(r) / det;
    a += da;
    b += db;
    s += ds;
    if (da * da + db * db + ds * ds < 1e-24) break;
  }
  xi[0] = 1 - a - b;
  xi[1] = a;
  xi[2] = b;
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(s);
}

Location SurfaceFitter::Impl::locate_impl(int near, const Vec3& p) const {
  Location best;
  best.bary = Eigen::Vector3d(1, 0, 0);
  double best_out = std::numeric_limits<double>::infinity(), best_s = best_out;
  int best_face = -1;
  auto better = [](double out, double s, double bo, double bs) {
    const bool in = out <= kTau, bin = bo <= kTau;
    if (in != bin) return in;
    return in ? std::abs(s) < std::abs(bs) : out < bo;
  };
  double bxi[3] = {1, 0, 0};
  auto test = [&](int f) {
    double xi[3], s;
    if (!newton(f, p, xi, s)) return;
    const double out = std::max(0.0, -std::min({xi[0], xi[1], xi[2]}));
    if (best_face < 0 || better(out, s, best_out, best_s)) {
      best_face = f;
      best_out = out;
      best_s = s;
      std::copy(xi, xi + 3, bxi);
    }
  };
  // 1-ring in rotation order, first containing triangle wins.
  for (int k = adj.vf_offset[near]; k < adj.vf_offset[near + 1]; ++k) {
    test(adj.vf[k]);
    if (best_out <= kTau) break;
  }
  if (!(best_out <= kTau)) {  // 2-ring: keep the best
    // Each face once [ours]: the neighbours' fans overlap (a valence-6 2-ring lists 36 faces,
    // 12 of them new), and testing a face again cannot change the best (ties keep the first),
    // so skipping the repeats gives the same location. Rings of more than kDedup faces (lat-long
    // poles) are tested as listed.
    constexpr int kDedup = 96;
    int listed = 0;
    for (int k = adj.vv_offset[near]; k < adj.vv_offset[near + 1]; ++k) {
      const int nb = adj.vv[k];
      listed += adj.vf_offset[nb + 1] - adj.vf_offset[nb];
    }
    const int ring1 = adj.vf_offset[near + 1] - adj.vf_offset[near];
    const bool dedup = listed + ring1 <= kDedup;
    std::array<int, kDedup> seen;  // the faces tested (the 1-ring's all were), when dedup
    int n_seen = 0;
    if (dedup)
      for (int k = adj.vf_offset[near]; k < adj.vf_offset[near + 1]; ++k) seen[static_cast<size_t>(n_seen++)] = adj.vf[k];
    for (int k = adj.vv_offset[near]; k < adj.vv_offset[near + 1]; ++k) {
      const int nb = adj.vv[k];
      for (int q = adj.vf_offset[nb]; q < adj.vf_offset[nb + 1]; ++q) {
        const int f = adj.vf[q];
        if (dedup) {
          if (std::find(seen.begin(), seen.begin() + n_seen, f) != seen.begin() + n_seen) continue;
          seen[static_cast<size_t>(n_seen++)] = f;
        }
        test(f);
      }
    }
  }
  if (best_face < 0) {
    best.fallback = true;
    best.outside = std::numeric_limits<double>::infinity();
    // Degenerate neighbourhood: snap to the vertex itself through any incident face.
    if (adj.vf_offset[near] < adj.vf_offset[near + 1]) {
      const int f = adj.vf[adj.vf_offset[near]];
      best.face = FaceHandle(f);
      for (int i = 0; i < 3; ++i) best.bary[i] = adj.faces[f][i] == near ? 1.0 : 0.0;
    }
    return best;
  }
  best.face = FaceHandle(best_face);
  best.outside = best_out;
  best.fallback = best_out > kTau;
  double sum = 0;
  for (int i = 0; i < 3; ++i) sum += (bxi[i] = std::max(bxi[i], 0.0));
  if (!(sum > 0)) {
    bxi[0] = 1;
    bxi[1] = bxi[2] = 0;
    sum = 1;
  }
  best.bary = Eigen::Vector3d(bxi[0], bxi[1], bxi[2]) / sum;
  best.height = best_s;
  return best;
}

Location SurfaceFitter::Impl::locate_copies(int near, const Vec3& p) const {
  Location best = locate_impl(near, p);
  if (next_copy.empty()) return best;
  for (int c = next_copy[static_cast<size_t>(near)]; c != near; c = next_copy[static_cast<size_t>(c)]) {
    const Location l = locate_impl(c, p);
    const bool in = l.outside <= kTau, bin = best.outside <= kTau;
    if (in != bin ? in : (in ? std::abs(l.height) < std::abs(best.height) : l.outside < best.outside))
      best = l;
  }
  return best;
}

Vec3 SurfaceFitter::Impl::blend(const Location& loc) const {
  const auto& t = adj.faces[loc.face.idx()];
  const Vec3 p = loc.bary[0] * pts[t[0]] + loc.bary[1] * pts[t[1]] + loc.bary[2] * pts[t[2]];
  Vec3 q = Vec3::Zero();
  for (int i = 0; i < 3; ++i)
    if (loc.bary[i] != 0) q += loc.bary[i] * fits[t[i]].eval(p);
  return q;
}

Vec3 SurfaceFitter::evaluate(FaceHandle f, const Eigen::Vector3d& bary) const {
  Location loc;
  loc.face = f;
  loc.bary = bary;
  return impl_->blend(loc);
}

Vec3 SurfaceFitter::evaluate_edge(VertexHandle a, VertexHandle b, double t) const {
  const VertexFit &fa = impl_->fits[a.idx()], &fb = impl_->fits[b.idx()];
  const Vec3 p = (1 - t) * fa.origin + t * fb.origin;
  if (t == 0) return fa.eval(p);
  if (t == 1) return fb.eval(p);
  return (1 - t) * fa.eval(p) + t * fb.eval(p);
}

Location SurfaceFitter::locate(VertexHandle near, const Vec3& p) const {
  Location loc = impl_->locate_copies(near.idx(), p);
  if (loc.fallback) impl_->fallbacks.fetch_add(1, std::memory_order_relaxed);
  return loc;
}

Location SurfaceFitter::locate_global(const Vec3& p) const {
  Impl& m = *impl_;
  std::call_once(m.grid_once, [&] {
    m.grid = std::make_unique<VertexGrid>(m.pts, std::max(m.mean_edge, 1e-300));
  });
  thread_local std::vector<int> cand;  // reused: one query per located point
  m.grid->nearest(p, 1, cand);
  if (cand.empty()) throw InvalidInput("SurfaceFitter::locate_global: empty mesh");
  const int first = cand[0];
  Location loc = m.locate_copies(first, p);
  if (loc.fallback) {
    m.grid->nearest(p, 12, cand);
    for (int c : cand) {
      if (c == first) continue;
      Location l2 = m.locate_copies(c, p);
      if (l2.outside < loc.outside) loc = l2;
      if (!loc.fallback) break;
    }
  }
  // The nearest input vertex lies on the reconstruction, so a location whose surface point is
  // farther from p than that vertex is not p's closest [ours]. On a coarse, curved mesh the
  // prisms of the nearest vertex's triangles can hold p far up their fitted normals
  // (decimated bunny, 606 vertices: points 0.05-0.17 mean edges from the input's facets were
  // placed, and measured, 1-3 edges away). Then the 12 nearest vertices' locations compete by
  // the distance of their surface points, and the vertex itself is the last resort.
  const double to_vertex = (m.pts[static_cast<size_t>(first)] - p).norm();
  if (loc.face.is_valid() && (m.blend(loc) - p).norm() > to_vertex) {
    double best = (m.blend(loc) - p).norm();
    m.grid->nearest(p, 12, cand);
    for (int c : cand) {
      const Location l2 = m.locate_copies(c, p);
      if (!l2.face.is_valid()) continue;
      const double d = (m.blend(l2) - p).norm();
      if (d < best) best = d, loc = l2;
    }
    if (best > to_vertex && m.adj.vf_offset[first] < m.adj.vf_offset[first + 1]) {
      const int f = m.adj.vf[static_cast<size_t>(m.adj.vf_offset[first])];
      loc.face = FaceHandle(f);
      loc.outside = 0;
      loc.fallback = false;
      for (int i = 0; i < 3; ++i) loc.bary[i] = m.adj.faces[f][i] == first ? 1.0 : 0.0;
      loc.height = (p - m.pts[static_cast<size_t>(first)]).dot(m.fits[static_cast<size_t>(first)].w);
    }
  }
  if (loc.fallback) m.fallbacks.fetch_add(1, std::memory_order_relaxed);
  return loc;
}

Location SurfaceFitter::locate_from(FaceHandle start, const Vec3& p) const {
  const Impl& m = *impl_;
  // The face of vertex a other than f that has vertex b (-1 at a boundary of the mesh).
  auto across = [&](int f, int a, int b) {
    for (int k = m.adj.vf_offset[a]; k < m.adj.vf_offset[a + 1]; ++k) {
      const int g = m.adj.vf[k];
      if (g == f) continue;
      const auto& t = m.adj.faces[g];
      if (t[0] == b || t[1] == b || t[2] == b) return g;
    }
    return -1;
  };
  int f = start.idx(), prev = -1;
  double xi[3] = {1, 0, 0};
  for (int step = 0; step < 100000; ++step) {  // a walk visits each face at most a few times
    const auto& t = m.adj.faces[f];
    const Vec3 &a = m.pts[t[0]], &b = m.pts[t[1]], &c = m.pts[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double nn = n.squaredNorm();
    if (!(nn > 0)) break;
    xi[0] = n.dot((c - b).cross(p - b)) / nn;  // flat barycentrics of p's projection
    xi[1] = n.dot((a - c).cross(p - c)) / nn;
    xi[2] = 1 - xi[0] - xi[1];
    const int k = static_cast<int>(std::min_element(xi, xi + 3) - xi);
    if (xi[k] >= -1e-12) break;
    const int g = across(f, t[(k + 1) % 3], t[(k + 2) % 3]);
    if (g < 0 || g == prev) break;  // a boundary of the sheet, or back and forth on an edge
    prev = f;
    f = g;
  }
  const int k = static_cast<int>(std::max_element(xi, xi + 3) - xi);
  Location loc = m.locate_impl(m.adj.faces[f][static_cast<size_t>(k)], p);
  if (loc.fallback) m.fallbacks.fetch_add(1, std::memory_order_relaxed);
  return loc;
}

Vec3 SurfaceFitter::project(VertexHandle near, const Vec3& p) const {
  const Location loc = locate(near, p);
  return loc.face.is_valid() ? impl_->blend(loc) : impl_->pts[near.idx()];
}

Vec3 SurfaceFitter::project_global(const Vec3& p) const {
  const Location loc = locate_global(p);
  return loc.face.is_valid() ? impl_->blend(loc) : p;
}

Vec3 SurfaceFitter::project_linear(VertexHandle near, const Vec3& p) const {
  const Location loc = locate(near, p);
  if (!loc.face.is_valid()) return impl_->pts[near.idx()];
  const auto& t = impl_->adj.faces[loc.face.idx()];
  return loc.bary[0] * impl_->pts[t[0]] + loc.bary[1] * impl_->pts[t[1]] +
         loc.bary[2] * impl_->pts[t[2]];
}

int64_t SurfaceFitter::fallback_count() const {
  return impl_->fallbacks.load(std::memory_order_relaxed);
}

}  // namespace remesh::fitting

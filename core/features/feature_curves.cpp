#include "core/features/feature_curves.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/features/features.h"
#include "core/geometry/angles.h"
#include "core/mesh/curve.h"

namespace remesh::features {
namespace {

double smallest_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  const auto t = geometry::triangle_angles(a, b, c);
  return std::min({t[0], t[1], t[2]});
}

/// Worst angle of v's faces and whether none flips, with v at p (old normals from `mesh`).
std::pair<double, bool> fan_quality(const TriMesh& mesh, VertexHandle v, const Vec3& p) {
  double worst = M_PI;
  bool ok = true;
  for (FaceHandle f : mesh.vf_range(v)) {
    std::array<Vec3, 3> x, y;
    size_t i = 0;
    for (VertexHandle w : mesh.fv_range(f)) {
      x[i] = mesh.point(w);
      y[i++] = w == v ? p : mesh.point(w);
    }
    const Vec3 n_old = (x[1] - x[0]).cross(x[2] - x[0]), n_new = (y[1] - y[0]).cross(y[2] - y[0]);
    if (!(n_new.dot(n_old) > 0)) ok = false;
    worst = std::min(worst, smallest_angle(y[0], y[1], y[2]));
  }
  return {worst, ok};
}

}  // namespace

FeatureCurves::FeatureCurves(const TriMesh& m, int degree) : degree_(std::max(3, degree)) {
  std::vector<char> seen(m.n_edges(), 0);
  auto walk = [&](HalfedgeHandle h) {
    Chain c;
    c.points.push_back(m.point(m.from_vertex_handle(h)));
    const VertexHandle start = m.from_vertex_handle(h);
    for (;;) {
      const EdgeHandle e = m.edge_handle(h);
      seen[static_cast<size_t>(e.idx())] = 1;
      const VertexHandle v = m.to_vertex_handle(h);
      if (v == start && !is_corner(m, v)) {
        c.closed = true;
        break;
      }
      c.points.push_back(m.point(v));
      if (is_corner(m, v)) break;
      HalfedgeHandle nx;
      for (HalfedgeHandle g : m.voh_range(v))
        if (m.edge_handle(g) != e && is_feature(m, g) && !seen[static_cast<size_t>(m.edge_handle(g).idx())])
          nx = g;
      if (!nx.is_valid()) break;
      h = nx;
    }
    const size_t n = c.points.size();
    for (size_t i = 0; i < n; ++i) {
      c.s.push_back(c.length);
      if (i + 1 < n || c.closed) c.length += (c.points[(i + 1) % n] - c.points[i]).norm();
    }
    if (n >= 2 && c.length > 0) chains_.push_back(std::move(c));
  };
  for (VertexHandle v : m.vertices()) {
    if (!is_corner(m, v)) continue;
    for (HalfedgeHandle h : m.voh_range(v))
      if (is_feature(m, h) && !seen[static_cast<size_t>(m.edge_handle(h).idx())]) walk(h);
  }
  for (EdgeHandle e : m.edges())
    if (is_feature(m, e) && !seen[static_cast<size_t>(e.idx())]) walk(m.halfedge_handle(e, 0));
}

Vec3 FeatureCurves::evaluate(int id, double s) const {
  const Chain& c = chain(id);
  const auto n = static_cast<long>(c.points.size());
  if (c.closed) {
    s = std::fmod(s, c.length);
    if (s < 0) s += c.length;
  } else {
    s = std::clamp(s, 0.0, c.length);
  }
  const long last = c.closed ? n - 1 : n - 2;
  const long i = std::clamp<long>(
      static_cast<long>(std::upper_bound(c.s.begin(), c.s.end(), s) - c.s.begin()) - 1, 0, last);
  const long count = std::min<long>(degree_ + 1, n);
  long start = i - (count - 2) / 2;
  if (!c.closed) start = std::clamp<long>(start, 0, n - count);
  std::array<std::pair<double, Vec3>, 8> st;
  for (long k = 0; k < count; ++k) {
    const long j = start + k;
    const long w = ((j % n) + n) % n;
    const double shift = j < 0 ? -c.length : (j >= n ? c.length : 0.0);
    st[static_cast<size_t>(k)] = {c.s[static_cast<size_t>(w)] + shift, c.points[static_cast<size_t>(w)]};
  }
  return lagrange_point(std::span(st.data(), static_cast<size_t>(count)), s);
}

FeatureCurves::Point FeatureCurves::locate_on(int id, const Vec3& p) const {
  const Chain& c = chain(id);
  Point best;
  best.chain = id;
  const size_t n = c.points.size(), segs = c.closed ? n : n - 1;
  for (size_t i = 0; i < segs; ++i) {
    const Vec3& a = c.points[i];
    const Vec3 d = c.points[(i + 1) % n] - a;
    const double l2 = d.squaredNorm();
    const double t = l2 > 0 ? std::clamp((p - a).dot(d) / l2, 0.0, 1.0) : 0.0;
    const double dist = (a + t * d - p).norm();
    if (dist < best.dist) {
      best.dist = dist;
      best.s = c.s[i] + t * std::sqrt(l2);
    }
  }
  return best;
}

FeatureCurves::Point FeatureCurves::locate(const Vec3& p) const {
  Point best;
  for (int id = 0; id < static_cast<int>(chains_.size()); ++id) {
    const Point q = locate_on(id, p);
    if (q.dist < best.dist) best = q;
  }
  return best;
}

double FeatureCurves::difference(int id, double s0, double s1) const {
  const Chain& c = chain(id);
  double d = s1 - s0;
  if (c.closed) {
    d = std::remainder(d, c.length);
  }
  return d;
}

double FeatureCurves::midpoint(int id, double s0, double s1) const {
  return s0 + 0.5 * difference(id, s0, s1);
}

Vec3 feature_edge_point(const TriMesh& mesh, EdgeHandle e) {
  const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
  const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
  // The curve neighbour of v other than `other` (invalid at a corner).
  auto beyond = [&](VertexHandle v, VertexHandle other) {
    VertexHandle p, n;
    if (!curve_neighbours(mesh, v, p, n)) return VertexHandle();
    if (p == other) return n;
    return n == other ? p : VertexHandle();
  };
  const VertexHandle pa = beyond(a, b), nb = beyond(b, a);
  const double lab = (mesh.point(b) - mesh.point(a)).norm();
  std::array<std::pair<double, Vec3>, 4> st;
  size_t m = 0;
  if (pa.is_valid() && pa != b) st[m++] = {-(mesh.point(a) - mesh.point(pa)).norm(), mesh.point(pa)};
  st[m++] = {0.0, mesh.point(a)};
  st[m++] = {lab, mesh.point(b)};
  if (nb.is_valid() && nb != a && nb != pa)
    st[m++] = {lab + (mesh.point(nb) - mesh.point(b)).norm(), mesh.point(nb)};
  return lagrange_point(std::span(st.data(), m), 0.5 * lab);
}

SlideResult slide_features(TriMesh& mesh, const FeatureCurves& curves, double max_dist) {
  SlideResult r;
  if (curves.size() == 0) return r;
  for (VertexHandle v : mesh.vertices()) {
    VertexHandle prev, next;
    if (!curve_neighbours(mesh, v, prev, next)) continue;
    const auto pv = curves.locate(mesh.point(v));
    if (!(pv.dist <= max_dist)) continue;
    const auto pp = curves.locate_on(pv.chain, mesh.point(prev));
    const auto pn = curves.locate_on(pv.chain, mesh.point(next));
    if (!(pp.dist <= max_dist && pn.dist <= max_dist)) continue;
    const double d1 = curves.difference(pv.chain, pv.s, pn.s);
    const double d2 = curves.difference(pv.chain, pv.s, pp.s);
    if (!(d1 * d2 < 0)) continue;
    // Candidates along the curve: the midpoint between the neighbours (full and half step)
    // first, then small steps either way; the one whose worst incident angle is largest wins
    // (ties: the earlier), if it is not worse than now.
    const double shift = 0.5 * (d1 + d2);
    const double span = std::min(std::abs(d1), std::abs(d2));
    const std::array<double, 6> steps{shift, 0.5 * shift, 0.2 * span, -0.2 * span, 0.1 * span,
                                      -0.1 * span};
    const double before = fan_quality(mesh, v, mesh.point(v)).first;
    double best = before;
    Vec3 best_p;
    bool found = false;
    for (double step : steps) {
      const Vec3 p = curves.evaluate(pv.chain, pv.s + step);
      const auto [worst, ok] = fan_quality(mesh, v, p);
      if (!ok || worst < best || (found && worst <= best)) continue;
      best = worst;
      best_p = p;
      found = true;
    }
    if (!found) continue;
    r.max_displacement = std::max(r.max_displacement, (best_p - mesh.point(v)).norm());
    mesh.set_point(v, best_p);
    ++r.moved;
  }
  return r;
}

}  // namespace remesh::features

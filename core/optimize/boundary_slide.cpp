#include "core/optimize/boundary_slide.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/mesh/curve.h"

namespace remesh::optimize {
namespace {

double smallest_angle(const Vec3& a, const Vec3& b, const Vec3& c) {
  auto at = [](const Vec3& apex, const Vec3& p, const Vec3& q) {
    const Vec3 u = p - apex, v = q - apex;
    return std::atan2(u.cross(v).norm(), u.dot(v));
  };
  return std::min({at(a, b, c), at(b, c, a), at(c, a, b)});
}

/// Worst angle of v's faces and whether none flips, with v at p (old normals from `mesh`).
std::pair<double, bool> fan_quality(const TriMesh& mesh, VertexHandle v, const Vec3& p) {
  double worst = M_PI;
  bool ok = true;
  for (FaceHandle f : mesh.vf_range(v)) {
    std::array<Vec3, 3> x, y;
    int i = 0;
    for (VertexHandle w : mesh.fv_range(f)) {
      x[static_cast<size_t>(i)] = mesh.point(w);
      y[static_cast<size_t>(i++)] = w == v ? p : mesh.point(w);
    }
    const Vec3 n_old = (x[1] - x[0]).cross(x[2] - x[0]), n_new = (y[1] - y[0]).cross(y[2] - y[0]);
    if (!(n_new.dot(n_old) > 0)) ok = false;
    worst = std::min(worst, smallest_angle(y[0], y[1], y[2]));
  }
  return {worst, ok};
}

}  // namespace

BoundaryCurves::BoundaryCurves(const TriMesh& reference, double corner_deg) {
  params_.assign(reference.n_vertices(), Param{});
  const double corner = corner_deg * M_PI / 180.0;
  std::vector<char> seen(reference.n_halfedges(), 0);
  for (HalfedgeHandle h0 : reference.halfedges()) {
    if (!reference.is_boundary(h0) || seen[static_cast<size_t>(h0.idx())]) continue;
    Loop loop;
    std::vector<VertexHandle> vs;
    HalfedgeHandle h = h0;
    do {
      seen[static_cast<size_t>(h.idx())] = 1;
      vs.push_back(reference.from_vertex_handle(h));
      h = reference.next_halfedge_handle(h);
    } while (h != h0 && !seen[static_cast<size_t>(h.idx())]);
    const size_t n = vs.size();
    for (size_t i = 0; i < n; ++i) {
      loop.points.push_back(reference.point(vs[i]));
      loop.s.push_back(loop.length);
      loop.length += (reference.point(vs[(i + 1) % n]) - reference.point(vs[i])).norm();
    }
    for (size_t i = 0; i < n; ++i)
      loop.corner.push_back(n < 5 || turning_angle(loop.points[(i + n - 1) % n], loop.points[i],
                                             loop.points[(i + 1) % n]) > corner);
    const int id = static_cast<int>(loops_.size());
    for (size_t i = 0; i < n; ++i)
      params_[static_cast<size_t>(vs[i].idx())] = {id, loop.s[i], loop.corner[i] != 0};
    loops_.push_back(std::move(loop));
  }
}

Vec3 BoundaryCurves::evaluate(int id, double s) const {
  const Loop& l = loops_[static_cast<size_t>(id)];
  const auto n = static_cast<long>(l.points.size());
  s = std::fmod(s, l.length);
  if (s < 0) s += l.length;
  const long i = std::clamp<long>(
      static_cast<long>(std::upper_bound(l.s.begin(), l.s.end(), s) - l.s.begin()) - 1, 0, n - 1);
  // Stencil i-1, i, i+1, i+2 with unwrapped parameters; not across a corner at i or i+1.
  auto at = [&](long k) {
    const long j = ((k % n) + n) % n;
    const double shift = k < 0 ? -l.length : (k >= n ? l.length : 0.0);
    return std::pair<double, Vec3>{l.s[static_cast<size_t>(j)] + shift,
                                   l.points[static_cast<size_t>(j)]};
  };
  std::array<std::pair<double, Vec3>, 4> st;
  size_t m = 0;
  if (!l.corner[static_cast<size_t>(i)]) st[m++] = at(i - 1);
  st[m++] = at(i);
  st[m++] = at(i + 1);
  if (!l.corner[static_cast<size_t>((i + 1) % n)]) st[m++] = at(i + 2);
  return lagrange_point(std::span(st.data(), m), s);
}

BoundarySlideResult slide_boundary(TriMesh& mesh, const BoundaryCurves& curves,
                                   std::vector<BoundaryCurves::Param>& params) {
  BoundarySlideResult r;
  for (VertexHandle v : mesh.vertices()) {
    if (static_cast<size_t>(v.idx()) >= params.size()) continue;
    BoundaryCurves::Param& pv = params[static_cast<size_t>(v.idx())];
    if (pv.loop < 0 || pv.corner || !mesh.is_boundary(v)) continue;
    HalfedgeHandle out;
    for (HalfedgeHandle h : mesh.voh_range(v))
      if (mesh.is_boundary(h)) out = h;
    if (!out.is_valid()) continue;
    const VertexHandle next = mesh.to_vertex_handle(out);
    const VertexHandle prev = mesh.from_vertex_handle(mesh.prev_halfedge_handle(out));
    const auto& pn = params[static_cast<size_t>(next.idx())];
    const auto& pp = params[static_cast<size_t>(prev.idx())];
    if (pn.loop != pv.loop || pp.loop != pv.loop) continue;
    const double len = curves.length(pv.loop);
    const double ahead = std::fmod(pn.s - pv.s + 2 * len, len);
    const double behind = std::fmod(pv.s - pp.s + 2 * len, len);
    if (!(ahead > 0 && behind > 0 && ahead + behind < 0.5 * len)) continue;
    const double shift = 0.5 * (ahead - behind);
    const double before = fan_quality(mesh, v, mesh.point(v)).first;
    for (double f : {1.0, 0.5}) {
      const double s = pv.s + f * shift;
      const Vec3 p = curves.evaluate(pv.loop, s);
      const auto [worst, ok] = fan_quality(mesh, v, p);
      if (!ok || worst < before) continue;
      r.max_displacement = std::max(r.max_displacement, (p - mesh.point(v)).norm());
      mesh.set_point(v, p);
      pv.s = std::fmod(s + len, len);
      ++r.moved;
      break;
    }
  }
  return r;
}

}  // namespace remesh::optimize

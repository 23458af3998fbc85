#include "core/adapt/adapt.h"
#include "core/adapt/detail/guards.h"
#include "core/adapt/detail/passes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <optional>
#include <vector>

#include <OpenMesh/Core/Utils/PropertyManager.hh>

#include "core/features/feature_curves.h"
#include "core/features/features.h"
#include "core/geometry/angles.h"
#include "core/mesh/curve.h"
#include "core/quality/intersection_guard.h"
#include "core/quality/self_intersection.h"

#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace remesh::adapt {
namespace {

using detail::turns_over;

constexpr double kDeg = std::numbers::pi / 180.0;

/// Lengths and angles of the (one or two) triangles incident to an edge. The angles are
/// computed when asked for (two arctangents an edge, where most edges are settled by their
/// lengths).
struct EdgeStats {
  double len = 0;
  double lmax = 0, lmin = 0;          // over all edges of the incident triangles
  double face_lmax[2] = {0, 0};       // longest edge of each triangle
  bool has_face[2] = {false, false};
  Vec3 apex[2], from[2], to[2];       // each triangle's corner opposite the edge, and the edge
  /// The angle opposite the edge in the triangle on `side` (-1: no triangle there).
  double opp_angle(int side) const {
    return has_face[side] ? geometry::corner_angle(apex[side], from[side], to[side]) : -1;
  }
};

EdgeStats edge_stats(const TriMesh& mesh, EdgeHandle e) {
  EdgeStats s;
  s.len = mesh.calc_edge_length(e);
  s.lmax = s.lmin = s.len;
  for (int side = 0; side < 2; ++side) {
    const HalfedgeHandle h = mesh.halfedge_handle(e, side);
    if (mesh.is_boundary(h)) continue;
    const HalfedgeHandle hn = mesh.next_halfedge_handle(h);
    const HalfedgeHandle hp = mesh.next_halfedge_handle(hn);
    const double l1 = mesh.calc_edge_length(hn), l2 = mesh.calc_edge_length(hp);
    s.face_lmax[side] = std::max({s.len, l1, l2});
    s.lmax = std::max({s.lmax, l1, l2});
    s.lmin = std::min({s.lmin, l1, l2});
    s.has_face[side] = true;
    s.apex[side] = mesh.point(mesh.to_vertex_handle(hn));
    s.from[side] = mesh.point(mesh.from_vertex_handle(h));
    s.to[side] = mesh.point(mesh.to_vertex_handle(h));
  }
  return s;
}

bool wants_split(const EdgeStats& s, const AdaptThresholds& t) {
  if (s.len >= s.lmax && s.len > t.L) return true;  // absolute longness
  if (!(s.len > t.l && s.lmin >= t.s)) return false;
  return std::max(s.opp_angle(0), s.opp_angle(1)) > t.theta_l;  // relative longness
}

bool wants_contract(const EdgeStats& s, const AdaptThresholds& t, double l_mesh) {
  for (int side = 0; side < 2; ++side)  // absolute small angle
    if (s.has_face[side] && s.face_lmax[side] < t.l && s.opp_angle(side) < t.theta_s) return true;
  if (s.len < t.short_abs) return true;                  // absolute shortness [ours]
  if (s.len < t.r * s.lmax) return true;                 // relative shortness
  if (s.len <= s.lmin && s.lmax < t.S) return true;      // absolute small triangle
  return s.lmax < t.R * l_mesh && s.lmax < t.l;          // relative small triangle
}

/// The pass's reconstruction, built when the pass first needs a point.
using LazySurface = std::function<const fitting::Reconstruction&()>;

/// The thresholds at edge e: scaled by the local size at its midpoint (sizing), else t.
AdaptThresholds local(const TriMesh& mesh, EdgeHandle e, const AdaptThresholds& t) {
  if (!t.sizing) return t;
  const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
  const Vec3 mid = 0.5 * (mesh.point(mesh.from_vertex_handle(h)) + mesh.point(mesh.to_vertex_handle(h)));
  return scaled(t, (*t.sizing)(mid) / t.l);
}

/// How sharply the feature curve turns at v (corner bit or not): an end or a junction (not
/// two feature edges) turns most.
double curve_turn(const TriMesh& mesh, VertexHandle v) {
  VertexHandle ends[2];
  int k = 0;
  for (HalfedgeHandle h : mesh.voh_range(v))
    if (features::is_feature(mesh, h) && k++ < 2) ends[k - 1] = mesh.to_vertex_handle(h);
  if (k != 2) return 2 * M_PI;
  return turning_angle(mesh.point(ends[0]), mesh.point(v), mesh.point(ends[1]));
}

/// Whether p, the surface point placed to split edge (xa, xb), lies within half the edge's
/// length of its midpoint [ours]. A surface point near an edge is far nearer (the sagitta,
/// l^2 / 8R for a curvature radius R); one beyond is the reconstruction's last resort where
/// the mesh has moved away from it (the input vertex nearest the midpoint). Splitting there
/// made long edges whose own points went farther still: in one pass on a coarse decimated
/// bunny (606 vertices, 0.15 across), split points 0.03, 0.26, 0.66 and 6.2 from their edges,
/// and 18 folded triangles (the pass was undone; 2 without them). [Contractions place
/// their point the same way and meet such points too (suzanne 404, bunny-decimated 11 over
/// a quarter edge). Keeping an endpoint there instead cost beetle-alt 27.4 -> 21.8 deg;
/// refusing them over a quarter target edge left bunny-decimated's input 1.36 edges from its
/// output (0.93 before), over half a target edge changed no real mesh.]
bool near_edge(const Vec3& xa, const Vec3& xb, const Vec3& p) {
  return (p - 0.5 * (xa + xb)).norm() <= 0.5 * (xb - xa).norm();
}

/// The guard of a split of e at p [ours]: the four (or two) triangles it makes keep their old
/// triangle's orientation (within 60 deg) and intersect no other face of the mesh.
bool split_allowed(const TriMesh& mesh, EdgeHandle e, const Vec3& p,
                   const quality::IntersectionGuard* guard) {
  std::vector<quality::TriangleRef> made;
  std::vector<FaceHandle> replaced;
  const int m = static_cast<int>(mesh.n_vertices());  // the new vertex's index to be
  for (int side = 0; side < 2; ++side) {
    const HalfedgeHandle h = mesh.halfedge_handle(e, side);
    if (mesh.is_boundary(h)) continue;
    const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    const VertexHandle c = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
    const Vec3 &xa = mesh.point(a), &xb = mesh.point(b), &xc = mesh.point(c);
    const Vec3 n_old = (xb - xa).cross(xc - xa);
    if (turns_over((p - xa).cross(xc - xa), n_old) || turns_over((xb - p).cross(xc - p), n_old))
      return false;
    made.push_back({{xa, p, xc}, {a.idx(), m, c.idx()}});
    made.push_back({{p, xb, xc}, {m, b.idx(), c.idx()}});
    replaced.push_back(mesh.face_handle(h));
  }
  const auto folds = quality::fold_change(mesh, replaced, made);
  if (folds.after > folds.before) return false;
  return !guard || !guard->adds_intersections(made, replaced);
}

/// Whether an end of e is in AdaptThresholds::frozen.
bool frozen(const TriMesh& mesh, EdgeHandle e, const AdaptThresholds& t) {
  if (!t.frozen) return false;
  const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
  return (*t.frozen)(mesh.point(mesh.from_vertex_handle(h))) ||
         (*t.frozen)(mesh.point(mesh.to_vertex_handle(h)));
}

/// Splits the candidates (sorted here, longest first), at most one split per face.
int64_t split_candidates(TriMesh& mesh, std::vector<std::pair<double, EdgeHandle>> cand,
                         const fitting::Reconstruction& surface, bool boundary_curves, bool guarded) {
  std::sort(cand.begin(), cand.end(), [](const auto& x, const auto& y) {
    return x.first > y.first || (x.first == y.first && x.second.idx() < y.second.idx());
  });
  auto modified = OpenMesh::makeTemporaryProperty<FaceHandle, bool>(mesh);
  for (FaceHandle f : mesh.faces()) modified[f] = false;
  std::optional<quality::IntersectionGuard> guard;
  if (guarded) guard.emplace(mesh);
  int64_t n = 0;
  for (const auto& [len, e] : cand) {
    bool skip = false;
    for (int side = 0; side < 2; ++side) {
      const FaceHandle f = mesh.face_handle(mesh.halfedge_handle(e, side));
      if (f.is_valid() && modified[f]) skip = true;
    }
    if (skip) continue;
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    // Feature edges are split on their curve, the rest on the surface.
    const bool on_curve = mesh.is_boundary(e) ? boundary_curves : mesh.status(e).feature();
    const Vec3 p = on_curve ? features::feature_edge_point(mesh, e) : surface.edge_point(a, b, 0.5);
    if (!near_edge(mesh.point(a), mesh.point(b), p)) continue;
    if (guarded && !split_allowed(mesh, e, p, &*guard)) continue;
    const VertexHandle m = features::split_feature_edge(mesh, e, p);
    std::vector<FaceHandle> around;
    for (FaceHandle f : mesh.vf_range(m)) modified[f] = true, around.push_back(f);
    if (guard) guard->update(around);
    ++n;
  }
  return n;
}

/// The live edges that `select` picks, with the length it gives, in edge order: chosen on the
/// job's threads in fixed chunks, so the list is the same for every thread count. `select`
/// only reads the mesh (std::nullopt: not picked).
template <class Select>
std::vector<std::pair<double, EdgeHandle>> select_edges(const TriMesh& mesh, const Select& select) {
  constexpr int64_t kChunk = 2048;
  const auto ne = static_cast<int64_t>(mesh.n_edges());
  std::vector<std::vector<std::pair<double, EdgeHandle>>> parts(static_cast<size_t>((ne + kChunk - 1) / kChunk));
  parallel_chunks(ne, 0, kChunk, [&](int64_t b, int64_t e, int) {
    std::vector<std::pair<double, EdgeHandle>> part;  // (a local: the parts' headers share cache lines)
    for (int64_t i = b; i < e; ++i) {
      const EdgeHandle edge(static_cast<int>(i));
      if (mesh.status(edge).deleted()) continue;
      if (const std::optional<double> len = select(edge)) part.emplace_back(*len, edge);
    }
    parts[static_cast<size_t>(b / kChunk)] = std::move(part);
  });
  std::vector<std::pair<double, EdgeHandle>> out;
  for (const auto& part : parts) out.insert(out.end(), part.begin(), part.end());
  return out;
}

int64_t split_pass_impl(TriMesh& mesh, const AdaptThresholds& t, const LazySurface& lazy_surface) {
  auto cand = select_edges(mesh, [&](EdgeHandle e) -> std::optional<double> {
    if (frozen(mesh, e, t)) return std::nullopt;
    const EdgeStats s = edge_stats(mesh, e);
    if (wants_split(s, local(mesh, e, t))) return s.len;
    return std::nullopt;
  });
  if (cand.empty()) return 0;
  return split_candidates(mesh, std::move(cand), lazy_surface(), t.boundary, t.guarded);
}

/// The guard of a contraction of halfedge h (from_vertex into to_vertex, placed at p) [ours]:
/// the triangles it keeps add no fold (quality::fold_change) and intersect no other face.
/// [A floor on their smallest angle (the smallest one it removes, or 30 deg) stopped the
/// coarsening of a smooth ellipsoid short: its fit order fell from 4.2 to 2.7 (adapt_test).]
bool collapse_guarded(const TriMesh& mesh, HalfedgeHandle h, const Vec3& p,
                      const quality::IntersectionGuard& guard) {
  const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
  const FaceHandle f0 = mesh.face_handle(h), f1 = mesh.opposite_face_handle(h);
  std::vector<quality::TriangleRef> made;
  std::vector<FaceHandle> replaced;
  auto consider = [&](FaceHandle f) {
    if (std::find(replaced.begin(), replaced.end(), f) != replaced.end()) return;
    replaced.push_back(f);
    if (f == f0 || f == f1) return;
    quality::TriangleRef t = quality::face_triangle(mesh, f);
    for (int k = 0; k < 3; ++k)
      if (t.vertices[k] == a.idx() || t.vertices[k] == b.idx()) t.vertices[k] = b.idx(), t.points[k] = p;
    made.push_back(t);
  };
  for (FaceHandle f : mesh.vf_range(a)) consider(f);
  for (FaceHandle f : mesh.vf_range(b)) consider(f);
  const auto folds = quality::fold_change(mesh, replaced, made);
  if (folds.after > folds.before) return false;
  return !guard.adds_intersections(made, replaced);
}

std::pair<int64_t, int64_t> contract_pass_impl(TriMesh& mesh, const AdaptThresholds& t,
                                               const LazySurface& lazy_surface,
                                               const std::function<bool(VertexHandle)>& fixed) {
  double l_mesh = 0;
  for (EdgeHandle e : mesh.edges()) l_mesh = std::max(l_mesh, mesh.calc_edge_length(e));
  auto cand = select_edges(mesh, [&](EdgeHandle e) -> std::optional<double> {
    if ((mesh.is_boundary(e) && !t.boundary) || frozen(mesh, e, t)) return std::nullopt;
    const EdgeStats s = edge_stats(mesh, e);
    if (wants_contract(s, local(mesh, e, t), l_mesh)) return s.len;
    return std::nullopt;
  });
  if (cand.empty()) return {0, 0};
  std::sort(cand.begin(), cand.end(), [](const auto& x, const auto& y) {
    return x.first < y.first || (x.first == y.first && x.second.idx() < y.second.idx());
  });
  const fitting::Reconstruction& surface = lazy_surface();
  auto modified = OpenMesh::makeTemporaryProperty<VertexHandle, bool>(mesh);
  for (VertexHandle v : mesh.vertices()) modified[v] = false;
  int64_t live = static_cast<int64_t>(mesh.n_vertices());
  int64_t n = 0, rejected = 0;
  std::optional<quality::IntersectionGuard> guard;
  if (t.guarded) guard.emplace(mesh);
  // Feature vertices stay where they are for contractions across (not along) their curve.
  auto is_fixed = [&](VertexHandle v) { return features::on_feature(mesh, v) || (fixed && fixed(v)); };
  for (const auto& [len0, e] : cand) {
    if (mesh.status(e).deleted() || (mesh.is_boundary(e) && !t.boundary)) continue;
    HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    if (modified[a] || modified[b]) continue;
    const AdaptThresholds te = local(mesh, e, t);
    if (!wants_contract(edge_stats(mesh, e), te, l_mesh)) continue;
    std::vector<HalfedgeHandle> tries;
    Vec3 p;
    if (features::is_feature(mesh, e)) {
      // Along a feature curve: keep the endpoint where the curve turns more; ends and
      // junctions never go, nor do the corners of creases. Boundary corners may: scans' holes
      // are jagged (measured on the bunny: keeping every boundary vertex that turns by more
      // than 30 deg left its adapted min angle at 12.6 deg, against 24.3 without).
      const bool boundary = mesh.is_boundary(e);
      auto stays = [&](VertexHandle v) {
        return (fixed && fixed(v)) || features::stays_on_curve(mesh, v, boundary);
      };
      const bool ua = stays(a), ub = stays(b);
      if ((ua && ub) || live <= 4) continue;
      const bool keep_a = ua || (!ub && curve_turn(mesh, a) >= curve_turn(mesh, b));
      tries = {keep_a ? mesh.opposite_halfedge_handle(h) : h};
      p = mesh.point(keep_a ? a : b);
    } else if (const bool fa = is_fixed(a), fb = is_fixed(b); (fa && fb) || live <= 4) {
      continue;
    } else if (fa) {
      tries = {mesh.opposite_halfedge_handle(h)};  // b -> a, keep a's position
      p = mesh.point(a);
    } else if (fb) {
      tries = {h};
      p = mesh.point(b);
    } else {
      tries = {h, mesh.opposite_halfedge_handle(h)};
      p = surface.edge_point(a, b, 0.5);
    }
    bool done = false;
    for (HalfedgeHandle hc : tries) {
      if (!detail::collapse_valid(mesh, hc, p, te)) continue;
      if (guard && !collapse_guarded(mesh, hc, p, *guard)) continue;
      const VertexHandle keep = mesh.to_vertex_handle(hc);
      const features::FeatureEdgeMemo memo(mesh, hc);
      mesh.collapse(hc);
      memo.restore(mesh);
      mesh.set_point(keep, p);
      if (guard) {
        std::vector<FaceHandle> around;
        for (FaceHandle f : mesh.vf_range(keep)) around.push_back(f);
        guard->update(around);
      }
      modified[keep] = true;
      --live;
      ++n;
      done = true;
      break;
    }
    if (!done) ++rejected;
  }
  return {n, rejected};
}

Vec3 face_normal_with(const TriMesh& mesh, FaceHandle f, VertexHandle moved_a, VertexHandle moved_b,
                      const Vec3& p) {
  std::array<Vec3, 3> x;
  int i = 0;
  for (VertexHandle v : mesh.fv_range(f)) x[i++] = (v == moved_a || v == moved_b) ? p : mesh.point(v);
  return (x[1] - x[0]).cross(x[2] - x[0]);
}

}  // namespace

AdaptThresholds resolve_thresholds(const AdaptOptions& o) {
  if (!(std::isfinite(o.h) && o.h > 0))
    throw InvalidInput("adapt: h (target edge length) must be finite and > 0");
  AdaptThresholds t;
  t.l = o.h;
  t.L = o.long_abs > 0 ? o.long_abs : 1.5 * o.h;
  t.s = o.long_min_short > 0 ? o.long_min_short : o.h * std::sqrt(0.005 / 0.07);
  t.theta_l = o.large_angle_deg * kDeg;
  t.theta_s = o.small_angle_deg * kDeg;
  t.r = o.rel_short;
  t.R = o.rel_small;
  t.S = o.small_abs > 0 ? o.small_abs : o.rel_small * o.h;
  t.normal_cos = o.normal_cos;
  t.short_abs = std::max(o.short_abs, 0.0);
  t.boundary = o.contract_boundary;
  t.guarded = o.guarded;
  if (o.sizing) t.sizing = &o.sizing;
  if (o.frozen) t.frozen = &o.frozen;
  return t;
}

AdaptThresholds scaled(const AdaptThresholds& t, double s) {
  AdaptThresholds u = t;
  u.sizing = nullptr;
  u.l *= s;
  u.L *= s;
  u.s *= s;
  u.S *= s;
  u.short_abs *= s;
  return u;
}

int64_t split_edges(TriMesh& mesh, std::vector<EdgeHandle> edges,
                    const fitting::Reconstruction& surface) {
  std::vector<std::pair<double, EdgeHandle>> cand;
  for (EdgeHandle e : edges)
    if (!mesh.status(e).deleted()) cand.emplace_back(mesh.calc_edge_length(e), e);
  return split_candidates(mesh, std::move(cand), surface, true, true);
}

bool link_condition(const TriMesh& mesh, HalfedgeHandle h) {
  const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
  std::vector<int> la, opp;
  for (VertexHandle v : mesh.vv_range(a)) la.push_back(v.idx());
  std::sort(la.begin(), la.end());
  if (!mesh.is_boundary(h)) opp.push_back(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)).idx());
  const HalfedgeHandle o = mesh.opposite_halfedge_handle(h);
  if (!mesh.is_boundary(o)) opp.push_back(mesh.to_vertex_handle(mesh.next_halfedge_handle(o)).idx());
  size_t common = 0;
  for (VertexHandle v : mesh.vv_range(b)) {
    if (!std::binary_search(la.begin(), la.end(), v.idx())) continue;
    if (std::find(opp.begin(), opp.end(), v.idx()) == opp.end()) return false;
    ++common;
  }
  return common == opp.size();
}

namespace detail {

bool collapse_valid(const TriMesh& mesh, HalfedgeHandle h, const Vec3& p, const AdaptThresholds& t) {
  const EdgeHandle e = mesh.edge_handle(h);
  const bool boundary = mesh.is_boundary(e);
  // OpenMesh declares is_collapse_ok non-const although it only reads the mesh.
  if ((boundary && !t.boundary) || !const_cast<TriMesh&>(mesh).is_collapse_ok(h)) return false;
  if (!link_condition(mesh, h)) return false;
  const VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
  if (boundary) {
    // The face's third vertex keeps a face; the loop keeps more than 3 edges.
    const HalfedgeHandle in = mesh.is_boundary(h) ? mesh.opposite_halfedge_handle(h) : h;
    const VertexHandle c = mesh.to_vertex_handle(mesh.next_halfedge_handle(in));
    if (mesh.valence(c) <= 2) return false;
    const HalfedgeHandle bh = mesh.opposite_halfedge_handle(in);  // the boundary half-edge
    int loop = 1;
    for (HalfedgeHandle x = mesh.next_halfedge_handle(bh); x != bh && loop <= 4;
         x = mesh.next_halfedge_handle(x))
      ++loop;
    if (loop <= 4) return false;
  } else {
    const VertexHandle c = mesh.to_vertex_handle(mesh.next_halfedge_handle(h));
    const VertexHandle d =
        mesh.to_vertex_handle(mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h)));
    if (mesh.valence(c) <= 3 || mesh.valence(d) <= 3) return false;
    // An interior feature edge: a closed feature curve keeps more than 3 edges, and the
    // triangles beside it must not have a second feature edge (it would merge two curves).
    if (mesh.status(e).feature()) {
      if (mesh.status(mesh.edge_handle(mesh.next_halfedge_handle(h))).feature() ||
          mesh.status(mesh.edge_handle(mesh.prev_halfedge_handle(h))).feature())
        return false;
      const HalfedgeHandle o = mesh.opposite_halfedge_handle(h);
      if (mesh.status(mesh.edge_handle(mesh.next_halfedge_handle(o))).feature() ||
          mesh.status(mesh.edge_handle(mesh.prev_halfedge_handle(o))).feature())
        return false;
      VertexHandle prev = a, v = b;
      for (int k = 0; k < 3; ++k) {
        VertexHandle p0, p1;
        if (!features::curve_neighbours(mesh, v, p0, p1)) break;
        const VertexHandle nx = p0 == prev ? p1 : p0;
        if (nx == a) return false;
        prev = v;
        v = nx;
      }
    }
  }
  const FaceHandle f0 = mesh.face_handle(h), f1 = mesh.opposite_face_handle(h);
  const double min_area = 1e-12 * t.l * t.l;
  for (VertexHandle v : {a, b}) {
    for (FaceHandle f : mesh.vf_range(v)) {
      if (f == f0 || f == f1) continue;
      const Vec3 n_old = mesh.calc_face_normal(f);
      const Vec3 n_new = face_normal_with(mesh, f, a, b, p);
      const double area = n_new.norm();
      if (!(area > min_area)) return false;
      if (n_new.dot(n_old) < t.normal_cos * area * n_old.norm()) return false;
    }
    for (VertexHandle w : mesh.vv_range(v)) {
      if (w == a || w == b) continue;
      if ((mesh.point(w) - p).norm() > t.L) return false;
    }
  }
  return true;
}

int64_t split_pass(TriMesh& mesh, const AdaptThresholds& t, const fitting::Reconstruction& surface) {
  return split_pass_impl(mesh, t, [&]() -> const fitting::Reconstruction& { return surface; });
}

std::pair<int64_t, int64_t> contract_pass(TriMesh& mesh, const AdaptThresholds& t,
                                          const fitting::Reconstruction& surface,
                                          const std::function<bool(VertexHandle)>& is_fixed) {
  return contract_pass_impl(mesh, t, [&]() -> const fitting::Reconstruction& { return surface; },
                            is_fixed);
}

}  // namespace detail

AdaptResult adapt(TriMesh& mesh, const AdaptOptions& options,
                  const fitting::ReconstructionFactory& factory) {
  const AdaptThresholds t = resolve_thresholds(options);
  const fitting::ReconstructionFactory make =
      factory ? factory
              : fitting::reconstruction_factory(fitting::ReconstructionKind::walf,
                                                fitting::FitOptions{.degree = options.degree});
  AdaptResult res;
  mesh.garbage_collection();
  for (int round = 0; round < options.max_rounds; ++round) {
    ++res.rounds;
    int64_t changes = 0;
    std::unique_ptr<fitting::Reconstruction> surface;
    auto lazy = [&]() -> const fitting::Reconstruction& {
      if (!surface) surface = make(mesh);
      return *surface;
    };
    if (options.split) {
      const int64_t n = split_pass_impl(mesh, t, lazy);
      res.n_splits += n;
      changes += n;
      // A split deletes nothing, so there is no garbage to collect (OpenMesh's
      // garbage_collection walks and permutes every property even then).
      surface.reset();
      if (options.max_vertices > 0 && static_cast<int64_t>(mesh.n_vertices()) > options.max_vertices)
        break;
    }
    if (options.contract) {
      const auto [n, rej] = contract_pass_impl(mesh, t, lazy, options.is_fixed);
      res.n_collapses += n;
      res.n_rejected += rej;
      changes += n;
      if (n > 0) mesh.garbage_collection();
      surface.reset();
    }
    if (changes == 0) {
      res.converged = true;
      break;
    }
  }
  return res;
}

}  // namespace remesh::adapt

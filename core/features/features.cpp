#include "core/features/features.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "core/geometry/angles.h"
#include "core/mesh/curve.h"
#include "core/quality/quality.h"
#include "core/util/disjoint_sets.h"
#include "core/util/errors.h"

namespace remesh::features {
namespace {

constexpr double kDeg = M_PI / 180.0;

/// Corners from the current bits: other than two feature edges, or a turn above the angle.
int64_t mark_corners(TriMesh& m, double corner_angle_deg) {
  int64_t n = 0;
  for (VertexHandle v : m.vertices()) {
    const int deg = feature_degree(m, v);
    bool corner = deg != 0 && deg != 2;
    if (deg == 2) {
      VertexHandle ends[2];
      int k = 0;
      for (HalfedgeHandle h : m.voh_range(v))
        if (is_feature(m, h)) ends[k++] = m.to_vertex_handle(h);
      corner = turning_angle(m.point(ends[0]), m.point(v), m.point(ends[1])) > corner_angle_deg * kDeg;
    }
    m.status(v).set_feature(corner);
    n += corner;
  }
  return n;
}

/// Tips (FeatureOptions::tip_defect_deg). The defects of a closed surface sum to 720 deg; the
/// apex of a cone of half-angle a has 360 (1 - sin a): 150 deg is a half-angle under 36 deg.
/// A cluster of more than kTipCluster vertices within half a mean edge is a dense pole (the
/// teapot's spout has one of 14), not a tip.
constexpr size_t kTipCluster = 6;

int64_t mark_tips(TriMesh& m, double tip_defect_deg) {
  if (!(tip_defect_deg > 0) || m.n_edges() == 0) return 0;
  const double r = 0.5 * quality::mean_edge_length(m);
  std::vector<double> defect(m.n_vertices(), 0);
  for (VertexHandle v : m.vertices()) {
    if (m.is_isolated(v) || m.is_boundary(v)) continue;
    double sum = 0;
    for (HalfedgeHandle h : m.voh_range(v)) {
      if (m.is_boundary(h)) continue;
      sum += geometry::corner_angle(m.point(v), m.point(m.to_vertex_handle(h)),
                                    m.point(m.to_vertex_handle(m.next_halfedge_handle(h))));
    }
    defect[static_cast<size_t>(v.idx())] = 2 * M_PI - sum;
  }
  // The vertices reached from v through edges within `radius` of it (up to limit + 1).
  std::vector<VertexHandle> cluster, stack;
  auto gather = [&](VertexHandle v, double radius, size_t limit) {
    cluster.assign(1, v);
    stack.assign(1, v);
    while (!stack.empty() && cluster.size() <= limit) {
      const VertexHandle x = stack.back();
      stack.pop_back();
      for (VertexHandle y : m.vv_range(x))
        if ((m.point(y) - m.point(v)).norm() < radius &&
            std::find(cluster.begin(), cluster.end(), y) == cluster.end()) {
          cluster.push_back(y);
          stack.push_back(y);
        }
    }
  };
  std::vector<double> total(m.n_vertices(), 0);
  for (VertexHandle v : m.vertices()) {
    const auto i = static_cast<size_t>(v.idx());
    if (!(defect[i] > 0) || feature_degree(m, v) > 0) continue;
    gather(v, r, kTipCluster);
    if (cluster.size() > kTipCluster) continue;
    for (VertexHandle x : cluster) total[i] += defect[static_cast<size_t>(x.idx())];
  }
  int64_t n = 0;
  for (VertexHandle v : m.vertices()) {
    const auto i = static_cast<size_t>(v.idx());
    if (!(total[i] > tip_defect_deg * kDeg)) continue;
    gather(v, 2 * r, std::numeric_limits<size_t>::max());
    bool largest = true;
    for (VertexHandle x : cluster) {
      const auto k = static_cast<size_t>(x.idx());
      if (total[k] > total[i] || (total[k] == total[i] && k < i)) largest = false;
    }
    if (!largest) continue;
    m.status(v).set_feature(true);
    ++n;
  }
  return n;
}

/// Needles and caps (an angle under 5 or over 170 degrees): their normals are too noisy to
/// call their edges creases.
bool is_sliver(const TriMesh& m, FaceHandle f) {
  std::array<Vec3, 3> x;
  size_t i = 0;
  for (VertexHandle v : m.fv_range(f)) x[i++] = m.point(v);
  for (double a : geometry::triangle_angles(x[0], x[1], x[2]))
    if (a < 5 * kDeg || a > 170 * kDeg) return true;
  return false;
}

/// Detected creases that are noise are dropped, per connected piece of detected edges (one
/// that touches no explicit feature): a piece of fewer than min_detected_chain edges, or one
/// that kinks (turns by more than the corner angle, or branches) at more than
/// max_kink_fraction of its vertices (junctions do not count: a box's corners are three
/// creases meeting): scans' sharp edges zigzag, creases do not.
void drop_noise(TriMesh& m, const FeatureOptions& o, const std::vector<char>& is_explicit,
                FeatureReport& r) {
  auto detected = [&](EdgeHandle e) {
    return !m.is_boundary(e) && m.status(e).feature() && !is_explicit[static_cast<size_t>(e.idx())];
  };
  DisjointSets sets(m.n_vertices());
  auto find = [&](int i) { return sets.find(i); };
  std::vector<int> degree(m.n_vertices(), 0);
  for (EdgeHandle e : m.edges()) {
    if (!detected(e)) continue;
    const HalfedgeHandle h = m.halfedge_handle(e, 0);
    const int a = m.from_vertex_handle(h).idx(), b = m.to_vertex_handle(h).idx();
    ++degree[static_cast<size_t>(a)];
    ++degree[static_cast<size_t>(b)];
    sets.unite(a, b);
  }
  std::vector<int> edges(m.n_vertices(), 0), vertices(m.n_vertices(), 0), kinks(m.n_vertices(), 0);
  std::vector<char> keep(m.n_vertices(), 0);
  for (EdgeHandle e : m.edges()) {
    if (!m.is_boundary(e) && m.status(e).feature() && is_explicit[static_cast<size_t>(e.idx())])
      keep[static_cast<size_t>(find(m.from_vertex_handle(m.halfedge_handle(e, 0)).idx()))] = 1;
    if (detected(e)) ++edges[static_cast<size_t>(find(m.from_vertex_handle(m.halfedge_handle(e, 0)).idx()))];
  }
  for (VertexHandle v : m.vertices()) {
    const auto i = static_cast<size_t>(v.idx());
    if (degree[i] == 0) continue;
    const auto c = static_cast<size_t>(find(v.idx()));
    ++vertices[c];
    if (degree[i] == 2) {
      Vec3 ends[2];
      int k = 0;
      for (HalfedgeHandle h : m.voh_range(v))
        if (detected(m.edge_handle(h))) ends[k++] = m.point(m.to_vertex_handle(h));
      kinks[c] += turning_angle(ends[0], m.point(v), ends[1]) > o.corner_angle_deg * kDeg;
    }
  }
  for (EdgeHandle e : m.edges()) {
    if (!detected(e)) continue;
    const auto c = static_cast<size_t>(find(m.from_vertex_handle(m.halfedge_handle(e, 0)).idx()));
    if (keep[c] || (edges[c] >= o.min_detected_chain &&
                    kinks[c] <= o.max_kink_fraction * vertices[c]))
      continue;
    m.status(e).set_feature(false);
    --r.crease_edges;
    ++r.dropped_short;
  }
}

/// The angle between the normals of the two faces of an interior edge (0 when one is
/// degenerate).
double dihedral(const TriMesh& m, EdgeHandle e) {
  const Vec3 n0 = m.calc_face_normal(m.face_handle(m.halfedge_handle(e, 0)));
  const Vec3 n1 = m.calc_face_normal(m.face_handle(m.halfedge_handle(e, 1)));
  const double l = n0.norm() * n1.norm();
  return l > 0 ? std::acos(std::clamp(n0.dot(n1) / l, -1.0, 1.0)) : 0;
}

/// Hysteresis [ours]: from each end of a kept crease (a vertex with one feature edge), the
/// crease goes on along the interior edge that turns least from it (by at most 45 degrees)
/// while that edge's dihedral angle stays above continue_angle_deg, until it meets another
/// feature or fades below it. Fandisk's creases fade from 90 to 40 degrees near their ends:
/// a 60 degree threshold alone stopped them short, and the optimization rounded their ends.
/// @return edges added.
int64_t extend_creases(TriMesh& m, const FeatureOptions& o, const std::vector<char>& near_fold) {
  const double min_dihedral = std::min(o.continue_angle_deg, o.feature_angle_deg) * kDeg;
  int64_t added = 0;
  std::vector<VertexHandle> ends;
  for (VertexHandle v : m.vertices())
    if (feature_degree(m, v) == 1) ends.push_back(v);
  for (VertexHandle v : ends) {
    for (int guard = 0; guard < 1 << 20; ++guard) {
      if (feature_degree(m, v) != 1 || near_fold[static_cast<size_t>(v.idx())]) break;
      VertexHandle u;
      for (HalfedgeHandle h : m.voh_range(v))
        if (is_feature(m, h)) u = m.to_vertex_handle(h);
      if (m.is_boundary(m.edge_handle(m.find_halfedge(u, v)))) break;  // not a crease
      const Vec3 dir = m.point(v) - m.point(u);
      HalfedgeHandle best;
      double best_turn = 45 * kDeg;
      for (HalfedgeHandle h : m.voh_range(v)) {
        const EdgeHandle e = m.edge_handle(h);
        if (m.is_boundary(e) || m.status(e).feature()) continue;
        const VertexHandle w = m.to_vertex_handle(h);
        if (near_fold[static_cast<size_t>(w.idx())]) continue;
        if (is_sliver(m, m.face_handle(h)) || is_sliver(m, m.opposite_face_handle(h))) continue;
        if (!(dihedral(m, e) > min_dihedral)) continue;
        const Vec3 d = m.point(w) - m.point(v);
        const double turn = geometry::angle_between(dir, d);
        if (turn < best_turn) best_turn = turn, best = h;
      }
      if (!best.is_valid()) break;
      m.status(m.edge_handle(best)).set_feature(true);
      ++added;
      v = m.to_vertex_handle(best);  // goes on from there while it is a new end
    }
  }
  return added;
}

}  // namespace

std::string FeatureReport::describe() const {
  return std::to_string(feature_edges()) + " feature edges (" + std::to_string(crease_edges) +
         " creases, " + std::to_string(explicit_edges) + " explicit, " +
         std::to_string(boundary_edges) + " boundary), " + std::to_string(corners) + " corners" +
         (dropped_short > 0 ? ", " + std::to_string(dropped_short) + " sharp edges taken for noise"
                            : std::string());
}

void clear_features(TriMesh& m) {
  for (EdgeHandle e : m.edges()) m.status(e).set_feature(false);
  for (VertexHandle v : m.vertices()) m.status(v).set_feature(false);
}

FeatureReport mark_features(TriMesh& m, const FeatureOptions& o) {
  if (!(o.feature_angle_deg >= 0) || !(o.corner_angle_deg >= 0) || !(o.tip_defect_deg >= 0))
    throw InvalidInput("feature_angle / corner_angle / tip_defect: must be >= 0 degrees");
  clear_features(m);
  FeatureReport r;
  std::vector<char> is_explicit(m.n_edges(), 0);
  for (const auto& [a, b] : o.edges) {
    const int n = static_cast<int>(m.n_vertices());
    HalfedgeHandle h;
    if (a >= 0 && a < n && b >= 0 && b < n) h = m.find_halfedge(VertexHandle(a), VertexHandle(b));
    if (!h.is_valid())
      throw InvalidInput("feature_edges: (" + std::to_string(a) + ", " + std::to_string(b) +
                         ") is not an edge of the mesh");
    const EdgeHandle e = m.edge_handle(h);
    if (m.is_boundary(e) || is_explicit[static_cast<size_t>(e.idx())]) continue;
    is_explicit[static_cast<size_t>(e.idx())] = 1;
    m.status(e).set_feature(true);
    ++r.explicit_edges;
  }
  std::vector<char> near_fold(m.n_vertices(), 0);
  if (o.feature_angle_deg > 0) {
    const double c = std::cos(o.feature_angle_deg * kDeg);
    // No crease touches a folded triangle: the untangle stage must be free to fix it.
    const std::vector<bool> folded = quality::folded_faces(m);
    for (FaceHandle f : m.faces())
      if (folded[static_cast<size_t>(f.idx())])
        for (VertexHandle v : m.fv_range(f)) near_fold[static_cast<size_t>(v.idx())] = 1;
    for (EdgeHandle e : m.edges()) {
      if (m.is_boundary(e) || m.status(e).feature()) continue;
      const HalfedgeHandle h = m.halfedge_handle(e, 0);
      if (near_fold[static_cast<size_t>(m.from_vertex_handle(h).idx())] ||
          near_fold[static_cast<size_t>(m.to_vertex_handle(h).idx())])
        continue;
      const FaceHandle f0 = m.face_handle(m.halfedge_handle(e, 0));
      const FaceHandle f1 = m.face_handle(m.halfedge_handle(e, 1));
      if (is_sliver(m, f0) || is_sliver(m, f1)) continue;
      const Vec3 n0 = m.calc_face_normal(f0);
      const Vec3 n1 = m.calc_face_normal(f1);
      const double l = n0.norm() * n1.norm();
      if (l > 0 && n0.dot(n1) < c * l) {
        m.status(e).set_feature(true);
        ++r.crease_edges;
      }
    }
  }
  for (EdgeHandle e : m.edges()) r.boundary_edges += m.is_boundary(e);
  if (r.crease_edges > 0) drop_noise(m, o, is_explicit, r);
  if (r.crease_edges > 0 && o.continue_angle_deg > 0) r.crease_edges += extend_creases(m, o, near_fold);
  r.corners = mark_corners(m, o.corner_angle_deg);
  r.tips = mark_tips(m, o.tip_defect_deg);
  r.corners += r.tips;
  return r;
}

int feature_degree(const TriMesh& m, VertexHandle v) {
  int n = 0;
  for (HalfedgeHandle h : m.voh_range(v)) n += is_feature(m, h);
  return n;
}

bool curve_neighbours(const TriMesh& m, VertexHandle v, VertexHandle& prev, VertexHandle& next) {
  if (is_corner(m, v)) return false;
  int k = 0;
  for (HalfedgeHandle h : m.voh_range(v)) {
    if (!is_feature(m, h)) continue;
    if (k == 0) prev = m.to_vertex_handle(h);
    if (k == 1) next = m.to_vertex_handle(h);
    ++k;
  }
  if (k != 2) return false;
  // Along a boundary, keep the boundary's direction (prev -> v -> next).
  for (HalfedgeHandle h : m.voh_range(v))
    if (m.is_boundary(h)) {
      next = m.to_vertex_handle(h);
      prev = m.from_vertex_handle(m.prev_halfedge_handle(h));
    }
  return true;
}

int64_t count_feature_edges(const TriMesh& m) {
  int64_t n = 0;
  for (EdgeHandle e : m.edges()) n += is_feature(m, e);
  return n;
}

bool has_tips(const TriMesh& m) {
  for (VertexHandle v : m.vertices())
    if (is_tip(m, v)) return true;
  return false;
}

bool has_interior_features(const TriMesh& m) {
  for (EdgeHandle e : m.edges())
    if (!m.is_boundary(e) && m.status(e).feature()) return true;
  return false;
}

std::vector<char> locked_vertices(const TriMesh& m) {
  const bool interior = has_interior_features(m);
  if (!interior && !has_tips(m)) return {};
  std::vector<char> locked(m.n_vertices(), 0);
  for (VertexHandle v : m.vertices())
    locked[static_cast<size_t>(v.idx())] = interior ? on_feature(m, v) : is_tip(m, v);
  return locked;
}

TriMesh cut_along_features(const TriMesh& mesh, std::vector<int>* source) {
  const int nv = static_cast<int>(mesh.n_vertices());
  // corner_vertex[f][i]: the copy used by face f's i-th corner (fv_range order).
  std::vector<std::array<int, 3>> corner(mesh.n_faces());
  std::vector<int> src(static_cast<size_t>(nv));
  std::iota(src.begin(), src.end(), 0);
  std::vector<FaceHandle> fan;
  for (VertexHandle v : mesh.vertices()) {
    fan.clear();
    for (FaceHandle f : mesh.vf_range(v)) fan.push_back(f);
    DisjointSets sectors(fan.size());
    auto find = [&](int i) { return sectors.find(i); };
    auto index_of = [&](FaceHandle f) {
      return static_cast<int>(std::find(fan.begin(), fan.end(), f) - fan.begin());
    };
    for (HalfedgeHandle h : mesh.voh_range(v)) {
      const EdgeHandle e = mesh.edge_handle(h);
      if (mesh.is_boundary(e) || mesh.status(e).feature()) continue;
      sectors.unite(index_of(mesh.face_handle(h)), index_of(mesh.opposite_face_handle(h)));
    }
    // Sector ids: the first face's sector keeps v's index.
    std::vector<std::pair<int, int>> ids;  // (root, vertex index)
    for (size_t i = 0; i < fan.size(); ++i) {
      const int r = find(static_cast<int>(i));
      auto it = std::find_if(ids.begin(), ids.end(), [&](const auto& x) { return x.first == r; });
      int id;
      if (it != ids.end()) {
        id = it->second;
      } else {
        id = ids.empty() ? v.idx() : static_cast<int>(src.size());
        if (!ids.empty()) src.push_back(v.idx());
        ids.emplace_back(r, id);
      }
      int k = 0;
      for (VertexHandle w : mesh.fv_range(fan[i])) {
        if (w == v) corner[static_cast<size_t>(fan[i].idx())][static_cast<size_t>(k)] = id;
        ++k;
      }
    }
  }
  TriMesh out;
  for (int i : src) out.add_vertex(mesh.point(VertexHandle(i)));
  for (FaceHandle f : mesh.faces()) {
    const auto& c = corner[static_cast<size_t>(f.idx())];
    const FaceHandle g = out.add_face(VertexHandle(c[0]), VertexHandle(c[1]), VertexHandle(c[2]));
    if (!g.is_valid())  // cannot happen for a manifold input; keep the faces' indices anyway
      throw InvalidInput("cut_along_features: face " + std::to_string(f.idx()) +
                         " could not be added to the cut mesh");
  }
  if (source) *source = std::move(src);
  return out;
}

FeatureEdgeMemo::FeatureEdgeMemo(const TriMesh& m, HalfedgeHandle h)
    : removed_(m.from_vertex_handle(h)), kept_(m.to_vertex_handle(h)) {
  for (VertexHandle v : {removed_, kept_})
    for (HalfedgeHandle g : m.voh_range(v))
      if (!m.is_boundary(m.edge_handle(g)) && m.status(m.edge_handle(g)).feature())
        pairs_.emplace_back(v, m.to_vertex_handle(g));
}

void FeatureEdgeMemo::restore(TriMesh& m) const {
  for (auto [a, b] : pairs_) {
    if (a == removed_) a = kept_;
    if (b == removed_) b = kept_;
    if (a == b) continue;
    const HalfedgeHandle h = m.find_halfedge(a, b);
    if (h.is_valid() && !m.is_boundary(m.edge_handle(h))) m.status(m.edge_handle(h)).set_feature(true);
  }
}

VertexHandle split_feature_edge(TriMesh& m, EdgeHandle e, const Vec3& p) {
  const HalfedgeHandle h = m.halfedge_handle(e, 0);
  const VertexHandle a = m.from_vertex_handle(h), b = m.to_vertex_handle(h);
  const bool feature = !m.is_boundary(e) && m.status(e).feature();
  const VertexHandle x = m.split(e, p);
  m.status(x).set_feature(false);
  for (HalfedgeHandle g : m.voh_range(x)) {
    const VertexHandle w = m.to_vertex_handle(g);
    m.status(m.edge_handle(g)).set_feature(feature && (w == a || w == b));
  }
  return x;
}

}  // namespace remesh::features

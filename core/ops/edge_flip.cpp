#include "core/ops/edge_flip.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <vector>

#include "core/geometry/angles.h"
#include "core/quality/intersection_guard.h"
#include "core/quality/quality.h"

namespace remesh::ops {
namespace {

struct Quad {
  VertexHandle a, b, c, d;
};

Quad quad_of(const TriMesh& mesh, EdgeHandle e) {
  const auto h = mesh.halfedge_handle(e, 0);
  const auto o = mesh.halfedge_handle(e, 1);
  return {mesh.from_vertex_handle(h), mesh.to_vertex_handle(h),
          mesh.to_vertex_handle(mesh.next_halfedge_handle(h)),
          mesh.to_vertex_handle(mesh.next_halfedge_handle(o))};
}

using geometry::corner_angle;

double max_angle(const Vec3& p, const Vec3& q, const Vec3& r) {
  const auto a = geometry::triangle_angles(p, q, r);
  return std::max({a[0], a[1], a[2]});
}

int effective_valence(const TriMesh& mesh, VertexHandle v, int delta) {
  const int ideal = mesh.is_boundary(v) ? 4 : 6;
  return static_cast<int>(mesh.valence(v)) + delta + (6 - ideal);
}

Vec3 face_normal(const TriMesh& mesh, FaceHandle f) {
  auto it = mesh.cfv_iter(f);
  const Vec3& x = mesh.point(*it);
  const Vec3& y = mesh.point(*++it);
  const Vec3& z = mesh.point(*++it);
  return (y - x).cross(z - x);
}

// Folded faces (quality::folded_faces: a face's normal against the sum of the normals of
// the other faces sharing a vertex with it, each counted once) among the faces incident to
// a, b, c or d: the only faces whose fold status a flip of the quad (a, b, c, d) can change.
// With S_v the sum of the normals of the faces at v, the neighbourhood sum of face g = (x, y,
// z) is S_x + S_y + S_z - 3 n_g - (normals of the three faces across g's edges): on a
// manifold those are the only faces with two vertices in g. Each S_v is computed once per
// call, so the cost is linear in the valences (a valence-448 pole costs about 3k normals).
class FoldCounter {
 public:
  int folded_around(const TriMesh& mesh, const std::array<VertexHandle, 4>& quad) {
    faces_.clear();
    sums_.clear();
    for (auto v : quad)
      for (auto g : mesh.vf_range(v)) faces_.push_back(g.idx());
    std::sort(faces_.begin(), faces_.end());
    faces_.erase(std::unique(faces_.begin(), faces_.end()), faces_.end());
    int n = 0;
    for (int gi : faces_) {
      const FaceHandle g(gi);
      const Vec3 ng = face_normal(mesh, g);
      Vec3 sum = -3.0 * ng;
      for (auto h : mesh.fh_range(g)) {
        sum += vertex_sum(mesh, mesh.to_vertex_handle(h));
        const auto o = mesh.opposite_halfedge_handle(h);
        if (!mesh.is_boundary(o)) sum -= face_normal(mesh, mesh.face_handle(o));
      }
      n += sum.norm() > 0 && ng.dot(sum) < 0;
    }
    return n;
  }

 private:
  Vec3 vertex_sum(const TriMesh& mesh, VertexHandle v) {
    const auto [it, fresh] = sums_.try_emplace(v.idx(), Vec3::Zero());
    if (fresh)
      for (auto g : mesh.vf_range(v)) it->second += face_normal(mesh, g);
    return it->second;
  }
  std::vector<int> faces_;
  std::unordered_map<int, Vec3> sums_;
};

}  // namespace

bool is_flip_valid(const TriMesh& mesh, EdgeHandle e, const FlipPolicy& policy) {
  // Rule 1; feature edges (features.h) are never flipped either.
  if (mesh.status(e).deleted() || mesh.is_boundary(e) || mesh.status(e).feature()) return false;
  if (policy.may_flip && !policy.may_flip(e)) return false;
  const Quad q = quad_of(mesh, e);
  if (q.c == q.d) return false;
  for (auto w : mesh.vv_range(q.c))
    if (w == q.d) return false;  // rule 2: (c, d) exists
  if (mesh.valence(q.a) <= 3 || mesh.valence(q.b) <= 3) return false;  // rule 3
  if (!mesh.is_flip_ok(e)) return false;
  // Rule 4: no fold.
  const Vec3 &a = mesh.point(q.a), &b = mesh.point(q.b), &c = mesh.point(q.c),
             &d = mesh.point(q.d);
  const Vec3 n1 = (b - a).cross(c - a), n2 = (a - b).cross(d - b);
  if (!(n1.norm() > 0) || !(n2.norm() > 0)) {
    // A degenerate old triangle: use the other one's normal alone.
    if (!(n1.norm() > 0) && !(n2.norm() > 0)) return false;
  }
  if (n1.norm() > 0 && n2.norm() > 0 && policy.feature_angle_deg < 180 &&
      n1.normalized().dot(n2.normalized()) < std::cos(policy.feature_angle_deg * M_PI / 180.0))
    return false;  // feature edge
  Vec3 nbar = (n1.norm() > 0 ? Vec3(n1.normalized()) : Vec3::Zero()) +
              (n2.norm() > 0 ? Vec3(n2.normalized()) : Vec3::Zero());
  if (!(nbar.norm() > 0)) return false;
  nbar.normalize();
  const double min_area = 1e-12 * (b - a).squaredNorm();
  const Vec3 m1 = (d - c).cross(b - c);  // (c, d, b)
  const Vec3 m2 = (c - d).cross(a - d);  // (d, c, a)
  if (!(m1.dot(nbar) > 0) || !(m2.dot(nbar) > 0)) return false;
  if (!(m1.norm() > min_area) || !(m2.norm() > min_area)) return false;
  // Strict convexity in the plane normal to nbar: segment cd crosses segment ab.
  auto orient = [&](const Vec3& p, const Vec3& r, const Vec3& s) {
    return (r - p).cross(s - p).dot(nbar);
  };
  const double oc = orient(a, b, c), od = orient(a, b, d);
  const double oa = orient(c, d, a), ob = orient(c, d, b);
  if (!(oc * od < 0 && oa * ob < 0)) return false;
  // Rule 5 [ours]: a new triangle whose three vertices are all on the boundary (fixed, so no
  // smoothing step can improve it) must not have a larger angle than both old triangles. On
  // the teapot, valence flips between nearly collinear boundary vertices made 155-171 degree
  // triangles that stayed.
  const bool bc = mesh.is_boundary(q.c), bd = mesh.is_boundary(q.d);
  if (bc && bd && (mesh.is_boundary(q.a) || mesh.is_boundary(q.b))) {
    const double old_max = std::max(max_angle(a, b, c), max_angle(b, a, d));
    if ((mesh.is_boundary(q.b) && max_angle(c, d, b) > old_max) ||
        (mesh.is_boundary(q.a) && max_angle(d, c, a) > old_max))
      return false;
  }
  return true;
}

FlipMeasure flip_measure(const TriMesh& mesh, EdgeHandle e, FlipCriterion criterion) {
  const Quad q = quad_of(mesh, e);
  FlipMeasure m;
  switch (criterion) {
    case FlipCriterion::valence: {
      const std::array<int, 4> before = {effective_valence(mesh, q.a, 0),
                                         effective_valence(mesh, q.b, 0),
                                         effective_valence(mesh, q.c, 0),
                                         effective_valence(mesh, q.d, 0)};
      const std::array<int, 4> after = {before[0] - 1, before[1] - 1, before[2] + 1,
                                        before[3] + 1};
      auto range = [](const std::array<int, 4>& v) {
        return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
      };
      auto sumsq = [](const std::array<int, 4>& v) {
        double s = 0;
        for (int x : v) s += std::pow(x - 6, 4);
        return s;
      };
      m.before = range(before), m.after = range(after);
      m.before2 = sumsq(before), m.after2 = sumsq(after);
      break;
    }
    case FlipCriterion::energy: {
      const Vec3 &a = mesh.point(q.a), &b = mesh.point(q.b), &c = mesh.point(q.c),
                 &d = mesh.point(q.d);
      m.before = quality::triangle_energy(a, b, c) + quality::triangle_energy(b, a, d);
      m.after = quality::triangle_energy(c, d, b) + quality::triangle_energy(d, c, a);
      break;
    }
    case FlipCriterion::angle: {
      const Vec3 &a = mesh.point(q.a), &b = mesh.point(q.b), &c = mesh.point(q.c),
                 &d = mesh.point(q.d);
      m.before = corner_angle(c, a, b) + corner_angle(d, b, a);
      m.after = corner_angle(a, d, c) + corner_angle(b, c, d);
      break;
    }
  }
  return m;
}

bool flip_improves(const TriMesh& mesh, EdgeHandle e, FlipCriterion criterion) {
  const auto m = flip_measure(mesh, e, criterion);
  if (criterion == FlipCriterion::valence)
    return m.after < m.before || (m.after == m.before && m.after2 < m.before2);
  return m.after < m.before - 1e-12;
}

namespace {

// try_flip with the criterion given as a predicate (flip_pass caches valences for it).
template <class Improves>
bool try_flip_if(TriMesh& mesh, EdgeHandle e, const Improves& improves, const FlipPolicy& policy,
                 quality::IntersectionGuard* guard = nullptr) {
  // The criterion first: on a mesh that is already good most edges stop there, before the
  // validity checks' geometry and ring walks.
  if (mesh.status(e).deleted() || mesh.is_boundary(e)) return false;
  if (!improves(e) || !is_flip_valid(mesh, e, policy)) return false;
  // No net new fold in the sense of quality::folded_faces [ours]: rule 4 only compares the
  // new triangles with the two old ones, which lets flips at creases and seams fold them
  // against their neighbourhood. Flips are their own inverse, so undo such a flip. The count
  // before the flip is only needed when the flipped neighbourhood has a fold.
  const Quad q = quad_of(mesh, e);
  thread_local FoldCounter folds;
  const std::array<VertexHandle, 4> around{q.a, q.b, q.c, q.d};
  mesh.flip(e);
  // Flipping back restores the edge but not the faces' sides: OpenMesh keeps each face on
  // its halfedge of e, so after two flips the two faces have exchanged triangles. The guard
  // finds faces by the cells and boxes of their last insertion, so it learns the two faces'
  // triangles whatever the outcome: refused (refuse) or made (at the end).
  const std::array<FaceHandle, 2> faces{mesh.face_handle(mesh.halfedge_handle(e, 0)),
                                        mesh.face_handle(mesh.halfedge_handle(e, 1))};
  auto refuse = [&] {
    if (guard) guard->update(faces);
    return false;
  };
  // No new intersection [ours]: the two new triangles make no more intersecting pairs than
  // the two old ones did (none, where the mesh has none).
  if (guard) {
    const std::array<quality::TriangleRef, 2> made{quality::face_triangle(mesh, faces[0]),
                                                   quality::face_triangle(mesh, faces[1])};
    mesh.flip(e);
    // (The query itself skips the two faces: they are the ones replaced.)
    if (guard->adds_intersections(made, faces)) return refuse();
    mesh.flip(e);
  }
  const int after = folds.folded_around(mesh, around);
  if (after > 0) {
    mesh.flip(e);
    if (after > folds.folded_around(mesh, around)) return refuse();
    mesh.flip(e);
  }
  if (guard) guard->update(faces);
  return true;
}

bool valence_improves(const std::array<int, 4>& before) {
  const std::array<int, 4> after = {before[0] - 1, before[1] - 1, before[2] + 1, before[3] + 1};
  auto range = [](const std::array<int, 4>& v) {
    return *std::max_element(v.begin(), v.end()) - *std::min_element(v.begin(), v.end());
  };
  auto sumsq = [](const std::array<int, 4>& v) {
    int s = 0;
    for (int x : v) s += (x - 6) * (x - 6) * (x - 6) * (x - 6);
    return s;
  };
  const int rb = range(before), ra = range(after);
  return ra < rb || (ra == rb && sumsq(after) < sumsq(before));
}

}  // namespace

bool try_flip(TriMesh& mesh, EdgeHandle e, FlipCriterion criterion, const FlipPolicy& policy) {
  return try_flip_if(
      mesh, e, [&](EdgeHandle x) { return flip_improves(mesh, x, criterion); }, policy);
}

FlipPassResult flip_pass(TriMesh& mesh, const FlipPassOptions& options) {
  FlipPassResult r;
  const size_t ne = mesh.n_edges();
  std::vector<char> queued(ne, 1);
  std::vector<EdgeHandle> queue;
  queue.reserve(ne);
  for (auto e : mesh.edges()) queue.push_back(e);
  std::vector<EdgeHandle> next;
  // Valence criterion: effective valences cached and updated per flip (OpenMesh's valence()
  // walks the ring, which costs 448 steps per query at a lat-long pole).
  std::vector<int> vt;
  if (options.criterion == FlipCriterion::valence) {
    vt.resize(mesh.n_vertices());
    for (auto v : mesh.vertices()) vt[v.idx()] = effective_valence(mesh, v, 0);
  }
  auto improves = [&](EdgeHandle e) {
    if (options.criterion != FlipCriterion::valence)
      return flip_improves(mesh, e, options.criterion);
    const Quad q = quad_of(mesh, e);
    return valence_improves({vt[q.a.idx()], vt[q.b.idx()], vt[q.c.idx()], vt[q.d.idx()]});
  };
  std::optional<quality::IntersectionGuard> guard;
  if (options.guard_intersections) guard.emplace(mesh);
  while (!queue.empty()) {
    if (r.passes >= options.max_passes) {
      r.capped = true;
      break;
    }
    ++r.passes;
    next.clear();
    for (auto e : queue) queued[e.idx()] = 0;
    for (auto e : queue) {
      Quad q;
      if (!vt.empty() && !mesh.is_boundary(e)) q = quad_of(mesh, e);
      if (!try_flip_if(mesh, e, improves, options.policy, guard ? &*guard : nullptr)) continue;
      ++r.flips;
      if (!vt.empty()) --vt[q.a.idx()], --vt[q.b.idx()], ++vt[q.c.idx()], ++vt[q.d.idx()];
      // The four outer edges of the quadrilateral (the flipped edge is now c-d).
      const auto h = mesh.halfedge_handle(e, 0), o = mesh.halfedge_handle(e, 1);
      for (auto g : {mesh.next_halfedge_handle(h), mesh.prev_halfedge_handle(h),
                     mesh.next_halfedge_handle(o), mesh.prev_halfedge_handle(o)}) {
        const auto oe = mesh.edge_handle(g);
        if (!queued[oe.idx()]) queued[oe.idx()] = 1, next.push_back(oe);
      }
    }
    std::swap(queue, next);
  }
  return r;
}

}  // namespace remesh::ops

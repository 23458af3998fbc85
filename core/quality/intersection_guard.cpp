#include "core/quality/intersection_guard.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

namespace remesh::quality {
namespace {

using Box = IntersectionGuard::Box;

Box box_of(const TriangleRef& t) {
  Box b{t.points[0], t.points[0]};
  for (int i = 1; i < 3; ++i) {
    b.lo = b.lo.cwiseMin(t.points[i]);
    b.hi = b.hi.cwiseMax(t.points[i]);
  }
  return b;
}

bool overlap(const Box& a, const Box& b) {
  return (a.lo.array() <= b.hi.array()).all() && (b.lo.array() <= a.hi.array()).all();
}

// A face spanning more cells than this goes into every query's candidates instead.
constexpr int64_t kMaxCellsPerFace = 512;
constexpr IntersectionGuard::Key kBigFaces = INT64_MIN;

}  // namespace

IntersectionGuard::IntersectionGuard(const TriMesh& mesh, double cell) : mesh_(&mesh) {
  if (!(cell > 0)) {
    double sum = 0;
    int64_t n = 0;
    for (EdgeHandle e : mesh.edges()) {
      sum += mesh.calc_edge_length(e);
      ++n;
    }
    cell = n > 0 ? 2 * sum / static_cast<double>(n) : 1;
  }
  cell_ = cell > 0 && std::isfinite(cell) ? cell : 1;
  grid_.reserve(mesh.n_faces());
  boxes_.resize(mesh.n_faces());
  for (FaceHandle f : mesh.faces()) insert(f);
}

IntersectionGuard::Key IntersectionGuard::key(int64_t i, int64_t j, int64_t k) const {
  // Cells whose keys collide share a bucket: more candidates, the same answers.
  const uint64_t h = static_cast<uint64_t>(i) * 73856093ull ^ static_cast<uint64_t>(j) * 19349663ull ^
                     static_cast<uint64_t>(k) * 83492791ull;
  return static_cast<Key>(h & 0x7fffffffffffffffull);
}

void IntersectionGuard::cells_of(const Vec3& lo, const Vec3& hi, std::vector<Key>& out) const {
  out.clear();
  int64_t a[3], b[3], cells = 1;
  for (int d = 0; d < 3; ++d) {
    const double l = std::floor(lo[d] / cell_), h = std::floor(hi[d] / cell_);
    if (!std::isfinite(l) || !std::isfinite(h) || h - l >= static_cast<double>(kMaxCellsPerFace)) {
      out.push_back(kBigFaces);
      return;
    }
    a[d] = static_cast<int64_t>(l);
    b[d] = static_cast<int64_t>(h);
    cells *= b[d] - a[d] + 1;
  }
  if (cells > kMaxCellsPerFace) {
    out.push_back(kBigFaces);
    return;
  }
  for (int64_t i = a[0]; i <= b[0]; ++i)
    for (int64_t j = a[1]; j <= b[1]; ++j)
      for (int64_t k = a[2]; k <= b[2]; ++k) out.push_back(key(i, j, k));
}

void IntersectionGuard::insert(FaceHandle f) {
  const Box b = box_of(face_triangle(*mesh_, f));
  if (boxes_.size() <= static_cast<size_t>(f.idx())) boxes_.resize(mesh_->n_faces());
  boxes_[static_cast<size_t>(f.idx())] = b;
  cells_of(b.lo, b.hi, insert_keys_);
  for (const Key k : insert_keys_) {
    auto& bucket = grid_[k];
    if (bucket.empty() || bucket.back() != f.idx()) bucket.push_back(f.idx());
  }
}

void IntersectionGuard::update(std::span<const FaceHandle> faces) {
  for (const FaceHandle f : faces)
    if (f.is_valid() && !mesh_->status(f).deleted()) insert(f);
}

bool IntersectionGuard::intersects(std::span<const TriangleRef> proposed,
                                   std::span<const FaceHandle> replaced) const {
  return hits(proposed, replaced, 0) > 0;
}

bool IntersectionGuard::adds_intersections(std::span<const TriangleRef> proposed,
                                           std::span<const FaceHandle> replaced) const {
  // Most changes make no intersecting pair at all, and then add none, whatever the replaced
  // faces made: count theirs only when the proposed triangles hit something.
  if (hits(proposed, replaced, 0) == 0) return false;
  std::vector<TriangleRef> old;
  for (const FaceHandle f : replaced) old.push_back(face_triangle(*mesh_, f));
  const int64_t before = hits(old, replaced, std::numeric_limits<int64_t>::max() - 1);
  return hits(proposed, replaced, before) > before;
}

int64_t IntersectionGuard::hits(std::span<const TriangleRef> proposed,
                                std::span<const FaceHandle> replaced, int64_t limit) const {
  int64_t n = 0;
  for (size_t i = 0; i < proposed.size(); ++i)
    for (size_t j = i + 1; j < proposed.size(); ++j)
      if (triangles_intersect(proposed[i], proposed[j]) && ++n > limit) return n;
  if (stamp_.size() < mesh_->n_faces()) stamp_.resize(mesh_->n_faces(), 0);
  std::vector<Key> keys;
  for (const TriangleRef& t : proposed) {
    if (++query_ == 0) {  // wrapped: forget every stamp
      std::fill(stamp_.begin(), stamp_.end(), 0);
      query_ = 1;
    }
    const Box b = box_of(t);
    auto hit = [&](int fi) {
      auto& s = stamp_[static_cast<size_t>(fi)];
      if (s == query_) return false;
      s = query_;
      const FaceHandle f(fi);
      if (mesh_->status(f).deleted()) return false;
      if (std::find(replaced.begin(), replaced.end(), f) != replaced.end()) return false;
      const Box& fb = boxes_[static_cast<size_t>(fi)];
      if (!overlap(b, fb)) return false;
      const TriangleRef other = face_triangle(*mesh_, f);
      assert(box_of(other).lo == fb.lo && box_of(other).hi == fb.hi && "a changed face not updated");
      return triangles_intersect(t, other);
    };
    cells_of(b.lo, b.hi, keys);
    if (keys.front() == kBigFaces) {  // a triangle over many cells: every face
      for (FaceHandle f : mesh_->faces())
        if (hit(f.idx()) && ++n > limit) return n;
      continue;
    }
    keys.push_back(kBigFaces);
    for (const Key k : keys) {
      const auto it = grid_.find(k);
      if (it == grid_.end()) continue;
      for (const int fi : it->second)
        if (hit(fi) && ++n > limit) return n;
    }
  }
  return n;
}

}  // namespace remesh::quality

namespace remesh::quality {

FoldChange fold_change(const TriMesh& mesh, std::span<const FaceHandle> replaced,
                       std::span<const TriangleRef> made) {
  // Faces: an old face by its index (>= 0), a made triangle i by -(i + 1).
  const int nv = static_cast<int>(mesh.n_vertices());
  std::vector<int> changed;  // vertices of the replaced and made triangles
  for (const FaceHandle f : replaced)
    for (VertexHandle v : mesh.fv_range(f)) changed.push_back(v.idx());
  for (const TriangleRef& t : made)
    for (const int v : t.vertices) changed.push_back(v);
  std::sort(changed.begin(), changed.end());
  changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
  auto is_changed = [&](int v) { return std::binary_search(changed.begin(), changed.end(), v); };
  auto is_replaced = [&](int f) {
    return std::find(replaced.begin(), replaced.end(), FaceHandle(f)) != replaced.end();
  };
  auto normal = [&](int id) -> Vec3 {
    if (id < 0) {
      const auto& p = made[static_cast<size_t>(-id - 1)].points;
      return (p[1] - p[0]).cross(p[2] - p[0]);
    }
    auto it = mesh.cfv_iter(FaceHandle(id));
    const Vec3 x = mesh.point(*it), y = mesh.point(*++it), z = mesh.point(*++it);
    return Vec3((y - x).cross(z - x));
  };
  auto vertices_of = [&](int id) -> std::array<int, 3> {
    if (id < 0) return made[static_cast<size_t>(-id - 1)].vertices;
    std::array<int, 3> r{};
    int k = 0;
    for (VertexHandle v : mesh.fv_range(FaceHandle(id))) r[static_cast<size_t>(k++)] = v.idx();
    return r;
  };
  // The faces at vertex v, before (after = false) or after the change.
  auto fan = [&](int v, bool after, std::vector<int>& out) {
    if (v >= 0 && v < nv)
      for (FaceHandle f : mesh.vf_range(VertexHandle(v)))
        if (!after || !is_replaced(f.idx())) out.push_back(f.idx());
    if (after && is_changed(v))
      for (size_t i = 0; i < made.size(); ++i)
        if (std::find(made[i].vertices.begin(), made[i].vertices.end(), v) != made[i].vertices.end())
          out.push_back(-static_cast<int>(i) - 1);
  };
  auto folded = [&](int id, bool after) {
    std::vector<int> around;
    for (const int v : vertices_of(id)) fan(v, after, around);
    std::sort(around.begin(), around.end());
    around.erase(std::unique(around.begin(), around.end()), around.end());
    Vec3 nbar = Vec3::Zero();
    for (const int g : around)
      if (g != id) nbar += normal(g);
    return nbar.norm() > 0 && normal(id).dot(nbar) < 0;
  };
  // The faces whose status can change: those with a changed vertex, before and after.
  FoldChange r;
  std::vector<int> region;
  for (const int v : changed) fan(v, false, region);
  std::sort(region.begin(), region.end());
  region.erase(std::unique(region.begin(), region.end()), region.end());
  for (const int g : region) r.before += folded(g, false);
  for (const int g : region)
    if (!is_replaced(g)) r.after += folded(g, true);
  for (size_t i = 0; i < made.size(); ++i) r.after += folded(-static_cast<int>(i) - 1, true);
  return r;
}

}  // namespace remesh::quality

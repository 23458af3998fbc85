#include "core/quality/intersection_guard.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "core/quality/quality.h"
#include "core/util/parallel.h"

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
// The dense grid has at most this many cells a face (plus a few): its cells are made coarser
// until it fits, which changes the candidates of a query, never an answer.
constexpr double kCellsPerFace = 8;
constexpr int64_t kMaxEntries = int64_t{1} << 30;
// Cell indices stay well inside int64_t (a face whose cells are beyond is a big one).
constexpr double kMaxCellIndex = 0x1p52;

}  // namespace

IntersectionGuard::IntersectionGuard(const TriMesh& mesh, double cell) : mesh_(&mesh) {
  if (!(cell > 0)) cell = 2 * mean_edge_length(mesh);  // (0 or not finite: 1, below)
  // The faces' boxes in fixed chunks on the job's threads.
  constexpr int64_t kChunk = 8192;
  cell_ = cell > 0 && std::isfinite(cell) ? cell : 1;
  boxes_.resize(mesh.n_faces());
  std::vector<int> live;
  live.reserve(mesh.n_faces());
  for (FaceHandle f : mesh.faces()) live.push_back(f.idx());
  const auto nl = static_cast<int64_t>(live.size());
  std::vector<Box> parts(static_cast<size_t>((nl + kChunk - 1) / kChunk),
                         Box{Vec3::Constant(std::numeric_limits<double>::infinity()),
                             Vec3::Constant(-std::numeric_limits<double>::infinity())});
  parallel_chunks(nl, 0, kChunk, [&](int64_t b, int64_t e, int) {
    Box all = parts[static_cast<size_t>(b / kChunk)];
    for (int64_t i = b; i < e; ++i) {
      const int f = live[static_cast<size_t>(i)];
      const Box box = box_of(face_triangle(mesh, FaceHandle(f)));
      boxes_[static_cast<size_t>(f)] = box;
      if (box.lo.allFinite() && box.hi.allFinite()) all.lo = all.lo.cwiseMin(box.lo), all.hi = all.hi.cwiseMax(box.hi);
    }
    parts[static_cast<size_t>(b / kChunk)] = all;
  });
  Box all{Vec3::Constant(std::numeric_limits<double>::infinity()),
          Vec3::Constant(-std::numeric_limits<double>::infinity())};
  for (const Box& part : parts) all.lo = all.lo.cwiseMin(part.lo), all.hi = all.hi.cwiseMax(part.hi);
  if (!(all.lo.array() <= all.hi.array()).all()) {  // no face with finite corners
    big_ = std::move(live);
    return;
  }
  // The dense grid spans the faces' cells: coarser cells until it has at most kCellsPerFace
  // cells a face and at most kMaxEntries (cell, face) entries (int offsets).
  for (;; cell_ *= 2) {
    double cells = 1;
    for (int d = 0; d < 3; ++d) {
      const double l = std::floor(all.lo[d] / cell_), h = std::floor(all.hi[d] / cell_);
      cells *= h - l + 1;
      if (!(std::abs(l) < kMaxCellIndex && std::abs(h) < kMaxCellIndex)) cells = HUGE_VAL;
      lo_[d] = cells < HUGE_VAL ? static_cast<int64_t>(l) : 0;
      dims_[d] = cells < HUGE_VAL ? static_cast<int64_t>(h - l + 1) : 0;
    }
    if (!(cells <= kCellsPerFace * static_cast<double>(live.size()) + 64)) continue;
    if (static_cast<int64_t>(live.size()) * kMaxCellsPerFace <= kMaxEntries) break;  // cannot exceed
    int64_t entries = 0;
    for (const int f : live) {
      const Box& b = boxes_[static_cast<size_t>(f)];
      const CellRange r = cells_of(b.lo, b.hi);
      if (!r.big) entries += (r.b[0] - r.a[0] + 1) * (r.b[1] - r.a[1] + 1) * (r.b[2] - r.a[2] + 1);
    }
    if (entries <= kMaxEntries) break;
  }
  // Counting sort of the (cell, face) entries: each cell's faces in face order.
  start_.assign(static_cast<size_t>(dims_[0] * dims_[1] * dims_[2]) + 1, 0);
  for (const int f : live) {
    const Box& b = boxes_[static_cast<size_t>(f)];
    const CellRange r = cells_of(b.lo, b.hi);
    if (r.big) {
      big_.push_back(f);
      continue;
    }
    for_each_cell(r, [&](int64_t i, int64_t j, int64_t k) { ++start_[static_cast<size_t>(dense(i, j, k)) + 1]; });
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  ids_.resize(static_cast<size_t>(start_.back()));
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (const int f : live) {
    const Box& b = boxes_[static_cast<size_t>(f)];
    const CellRange r = cells_of(b.lo, b.hi);
    if (r.big) continue;
    for_each_cell(r, [&](int64_t i, int64_t j, int64_t k) {
      ids_[static_cast<size_t>(fill[static_cast<size_t>(dense(i, j, k))]++)] = f;
    });
  }
}

IntersectionGuard::Key IntersectionGuard::key(int64_t i, int64_t j, int64_t k) const {
  // Cells whose keys collide share a bucket: more candidates, the same answers.
  const uint64_t h = static_cast<uint64_t>(i) * 73856093ull ^ static_cast<uint64_t>(j) * 19349663ull ^
                     static_cast<uint64_t>(k) * 83492791ull;
  return static_cast<Key>(h & 0x7fffffffffffffffull);
}

int64_t IntersectionGuard::dense(int64_t i, int64_t j, int64_t k) const {
  i -= lo_[0], j -= lo_[1], k -= lo_[2];
  if (i < 0 || j < 0 || k < 0 || i >= dims_[0] || j >= dims_[1] || k >= dims_[2]) return -1;
  return (i * dims_[1] + j) * dims_[2] + k;
}

IntersectionGuard::CellRange IntersectionGuard::cells_of(const Vec3& lo, const Vec3& hi) const {
  CellRange r;
  int64_t cells = 1;
  for (int d = 0; d < 3; ++d) {
    const double l = std::floor(lo[d] / cell_), h = std::floor(hi[d] / cell_);
    if (!(std::abs(l) < kMaxCellIndex && std::abs(h) < kMaxCellIndex) ||
        h - l >= static_cast<double>(kMaxCellsPerFace)) {
      r.big = true;
      return r;
    }
    r.a[d] = static_cast<int64_t>(l);
    r.b[d] = static_cast<int64_t>(h);
    cells *= r.b[d] - r.a[d] + 1;
  }
  r.big = cells > kMaxCellsPerFace;
  return r;
}

void IntersectionGuard::insert(FaceHandle f) {
  const Box b = box_of(face_triangle(*mesh_, f));
  if (boxes_.size() <= static_cast<size_t>(f.idx())) boxes_.resize(mesh_->n_faces());
  boxes_[static_cast<size_t>(f.idx())] = b;
  const CellRange r = cells_of(b.lo, b.hi);
  if (r.big) {
    if (big_.empty() || big_.back() != f.idx()) big_.push_back(f.idx());
    return;
  }
  for_each_cell(r, [&](int64_t i, int64_t j, int64_t k) {
    auto& bucket = inserted_[key(i, j, k)];
    if (bucket.empty() || bucket.back() != f.idx()) bucket.push_back(f.idx());
  });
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
    const CellRange r = cells_of(b.lo, b.hi);
    if (r.big) {  // a triangle over many cells: every face
      for (FaceHandle f : mesh_->faces())
        if (hit(f.idx()) && ++n > limit) return n;
      continue;
    }
    for (const int fi : big_)
      if (hit(fi) && ++n > limit) return n;
    // Every face whose box meets b is listed in a cell of r: in the dense grid where its
    // construction-time box put it, or among the cells of its last update.
    bool over = false;
    for_each_cell(r, [&](int64_t i, int64_t j, int64_t k) {
      if (over) return;
      if (const int64_t c = dense(i, j, k); c >= 0)
        for (int x = start_[static_cast<size_t>(c)]; x < start_[static_cast<size_t>(c) + 1]; ++x)
          if (hit(ids_[static_cast<size_t>(x)]) && ++n > limit) {
            over = true;
            return;
          }
      if (inserted_.empty()) return;
      const auto it = inserted_.find(key(i, j, k));
      if (it == inserted_.end()) return;
      for (const int fi : it->second)
        if (hit(fi) && ++n > limit) {
          over = true;
          return;
        }
    });
    if (over) return n;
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
  std::vector<int> around;  // (one buffer for every face's neighbourhood)
  auto folded = [&](int id, bool after) {
    around.clear();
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

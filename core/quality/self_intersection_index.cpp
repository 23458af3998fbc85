#include "core/quality/self_intersection.h"

// SelfIntersectionIndex: the hierarchy over a mesh's face boxes, its queries, its self-join and
// its incremental recount (the pair test itself: self_intersection.cpp).

#include <algorithm>

#include "core/util/parallel.h"

namespace remesh::quality {

namespace {

constexpr int kLeafSize = 4;

/// The nodes of build()'s tree over n faces: it splits at the middle, so the shape depends on
/// n alone, and a right child's number is known before its left sibling is built.
int subtree_nodes(int n) { return n <= kLeafSize ? 1 : 1 + subtree_nodes(n / 2) + subtree_nodes(n - n / 2); }

/// Subtrees of at least this many faces, down to kParallelDepth, are built as two parallel
/// tasks (bench/quality_bench, construction on 1 / 2 threads: 100k lat-long sphere 44.5 /
/// 26.3 ms, stanford-bunny 18.1 / 10.4 ms).
constexpr int kParallelFaces = 16384;
constexpr int kParallelDepth = 3;

template <class Box>
bool overlap(const Box& a, const Box& b) {
  for (int k = 0; k < 3; ++k)
    if (a.hi[k] < b.lo[k] || b.hi[k] < a.lo[k]) return false;
  return true;
}

template <class Box>
Box box_of(const std::array<Vec3, 3>& p) {
  return {p[0].cwiseMin(p[1]).cwiseMin(p[2]), p[0].cwiseMax(p[1]).cwiseMax(p[2])};
}

}  // namespace

SelfIntersectionIndex::SelfIntersectionIndex(const TriMesh& mesh) {
  points_.assign(mesh.n_vertices(), Vec3::Zero());
  for (auto v : mesh.vertices()) points_[v.idx()] = mesh.point(v);
  faces_.assign(mesh.n_faces(), {-1, -1, -1});
  boxes_.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    const TriangleRef t = face_triangle(mesh, f);
    faces_[f.idx()] = t.vertices;
    boxes_[f.idx()] = box_of<Box>(t.points);
    order_.push_back(f.idx());
  }
  if (!order_.empty()) {
    const int n = static_cast<int>(order_.size());
    nodes_.resize(static_cast<size_t>(subtree_nodes(n)));
    build(0, 0, n, 0);
  }
}

void SelfIntersectionIndex::refit(const TriMesh& mesh) {
  for (auto v : mesh.vertices()) points_[static_cast<size_t>(v.idx())] = mesh.point(v);
  for (const int f : order_) {
    const auto& c = faces_[static_cast<size_t>(f)];
    boxes_[static_cast<size_t>(f)] = box_of<Box>(
        {points_[static_cast<size_t>(c[0])], points_[static_cast<size_t>(c[1])], points_[static_cast<size_t>(c[2])]});
  }
  // build() numbers a node before its children, so children come first in reverse order.
  for (size_t id = nodes_.size(); id-- > 0;) {
    Node& n = nodes_[id];
    if (n.left < 0) {
      Box box = boxes_[static_cast<size_t>(order_[static_cast<size_t>(n.begin)])];
      for (int i = n.begin + 1; i < n.end; ++i) {
        const Box& b = boxes_[static_cast<size_t>(order_[static_cast<size_t>(i)])];
        box.lo = box.lo.cwiseMin(b.lo);
        box.hi = box.hi.cwiseMax(b.hi);
      }
      n.box = box;
    } else {
      const Box& l = nodes_[static_cast<size_t>(n.left)].box;
      const Box& r = nodes_[static_cast<size_t>(n.right)].box;
      n.box = {l.lo.cwiseMin(r.lo), l.hi.cwiseMax(r.hi)};
    }
  }
}

int SelfIntersectionIndex::build(int id, int begin, int end, int depth) {
  Node& node = nodes_[static_cast<size_t>(id)];
  Box box = boxes_[order_[begin]];
  Vec3 clo = box.lo + box.hi, chi = clo;  // box of the doubled box centres
  for (int i = begin + 1; i < end; ++i) {
    const Box& b = boxes_[order_[i]];
    box.lo = box.lo.cwiseMin(b.lo);
    box.hi = box.hi.cwiseMax(b.hi);
    clo = clo.cwiseMin(b.lo + b.hi);
    chi = chi.cwiseMax(b.lo + b.hi);
  }
  node.box = box;
  node.begin = begin;
  node.end = end;
  if (end - begin <= kLeafSize) return id + 1;
  int axis = 0;
  (chi - clo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int f, int g) {
                     const double cf = boxes_[f].lo[axis] + boxes_[f].hi[axis];
                     const double cg = boxes_[g].lo[axis] + boxes_[g].hi[axis];
                     return cf < cg || (cf == cg && f < g);
                   });
  // Preorder numbering: the left subtree takes the ids after this node, the right the rest.
  node.left = id + 1;
  if (depth < kParallelDepth && end - begin >= kParallelFaces) {
    // The halves are disjoint ranges of order_ and nodes_, and the right one's first id is
    // known from its sibling's size: the same tree on any number of threads.
    const int right = node.right = id + 1 + subtree_nodes(mid - begin);
    parallel_chunks(2, 0, 1, [&](int64_t half, int64_t, int) {
      if (half == 0) build(id + 1, begin, mid, depth + 1);
      else build(right, mid, end, depth + 1);
    });
    return right + subtree_nodes(end - mid);
  }
  node.right = build(id + 1, begin, mid, depth + 1);
  return build(node.right, mid, end, depth + 1);
}

template <class Visit>
bool SelfIntersectionIndex::visit_overlapping(const Box& box, Visit&& visit) const {
  if (nodes_.empty()) return false;
  // Median splits keep the depth at log2(faces / kLeafSize) + 1, and the stack holds at most
  // one pending node per level plus one.
  int stack[80];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[stack[--top]];
    if (!overlap(n.box, box)) continue;
    if (n.left < 0) {
      for (int i = n.begin; i < n.end; ++i)
        if (overlap(boxes_[order_[i]], box) && visit(order_[i])) return true;
    } else {
      stack[top++] = n.right;
      stack[top++] = n.left;
    }
  }
  return false;
}

TriangleRef SelfIntersectionIndex::triangle(FaceHandle f) const {
  TriangleRef t;
  t.vertices = faces_[f.idx()];
  for (int i = 0; i < 3; ++i) t.points[i] = points_[t.vertices[i]];
  return t;
}

std::vector<FaceHandle> SelfIntersectionIndex::intersecting_faces(
    const TriangleRef& t, std::span<const FaceHandle> ignore) const {
  std::vector<FaceHandle> out;
  visit_overlapping(box_of<Box>(t.points), [&](int g) {
    if (std::find(ignore.begin(), ignore.end(), FaceHandle(g)) == ignore.end() &&
        triangles_intersect(t, triangle(FaceHandle(g))))
      out.emplace_back(g);
    return false;
  });
  std::sort(out.begin(), out.end());
  return out;
}

bool SelfIntersectionIndex::intersects_any(const TriangleRef& t,
                                           std::span<const FaceHandle> ignore) const {
  return visit_overlapping(box_of<Box>(t.points), [&](int g) {
    return std::find(ignore.begin(), ignore.end(), FaceHandle(g)) == ignore.end() &&
           triangles_intersect(t, triangle(FaceHandle(g)));
  });
}

bool SelfIntersectionIndex::face_intersects_any(FaceHandle f) const {
  if (faces_[f.idx()][0] < 0) return false;
  const TriangleRef t = triangle(f);
  return visit_overlapping(boxes_[f.idx()], [&](int g) {
    return g != f.idx() && triangles_intersect(t, triangle(FaceHandle(g)));
  });
}

bool SelfIntersectionIndex::faces_intersect_any(std::span<const FaceHandle> faces) const {
  return std::any_of(faces.begin(), faces.end(), [&](FaceHandle f) { return face_intersects_any(f); });
}

void SelfIntersectionIndex::leaf_pairs(const Node& a, const Node& b, FacePairs& out) const {
  const bool same = &a == &b;
  for (int i = a.begin; i < a.end; ++i) {
    const int f = order_[i];
    const Box& bf = boxes_[f];
    if (!overlap(bf, b.box)) continue;
    const TriangleRef t = triangle(FaceHandle(f));
    for (int j = same ? i + 1 : b.begin; j < b.end; ++j) {
      const int g = order_[j];
      if (overlap(bf, boxes_[g]) && triangles_intersect(t, triangle(FaceHandle(g))))
        out.emplace_back(FaceHandle(std::min(f, g)), FaceHandle(std::max(f, g)));
    }
  }
}

void SelfIntersectionIndex::join(int a, int b, FacePairs& out) const {
  // The pairs of faces below a and b (a == b: the pairs within one node), each once: a node
  // pair whose boxes are apart holds none; otherwise the larger of two inner nodes is split
  // (an inner node joined with itself: its two children with themselves and each other).
  const Node& na = nodes_[static_cast<size_t>(a)];
  const Node& nb = nodes_[static_cast<size_t>(b)];
  if (a == b) {
    if (na.left < 0) return leaf_pairs(na, na, out);
    join(na.left, na.left, out);
    join(na.right, na.right, out);
    join(na.left, na.right, out);
    return;
  }
  if (!overlap(na.box, nb.box)) return;
  if (na.left < 0 && nb.left < 0) return leaf_pairs(na, nb, out);
  if (nb.left < 0 || (na.left >= 0 && na.end - na.begin >= nb.end - nb.begin)) {
    join(na.left, b, out);
    join(na.right, b, out);
  } else {
    join(a, nb.left, out);
    join(a, nb.right, out);
  }
}

FacePairs SelfIntersectionIndex::pairs(int threads) const {
  if (nodes_.empty()) return {};
  // The join's node pairs down to a fixed depth are the tasks (the same list for every thread
  // count); the pairs are sorted at the end, so the result does not depend on the threads.
  std::vector<std::pair<int, int>> tasks{{0, 0}}, deeper;
  for (int depth = 0; depth < 6; ++depth) {
    deeper.clear();
    for (const auto& [a, b] : tasks) {
      const Node& na = nodes_[static_cast<size_t>(a)];
      const Node& nb = nodes_[static_cast<size_t>(b)];
      if (a == b && na.left >= 0) {
        deeper.insert(deeper.end(), {{na.left, na.left}, {na.right, na.right}, {na.left, na.right}});
      } else if (a != b && !overlap(na.box, nb.box)) {
        continue;
      } else if (a != b && na.left >= 0) {
        deeper.insert(deeper.end(), {{na.left, b}, {na.right, b}});
      } else {
        deeper.emplace_back(a, b);
      }
    }
    tasks.swap(deeper);
  }
  std::vector<FacePairs> parts(tasks.size());
  parallel_chunks(static_cast<int64_t>(tasks.size()), threads, 1, [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i)
      join(tasks[static_cast<size_t>(i)].first, tasks[static_cast<size_t>(i)].second,
           parts[static_cast<size_t>(i)]);
  });
  FacePairs out;
  for (auto& p : parts) out.insert(out.end(), p.begin(), p.end());
  std::sort(out.begin(), out.end());
  return out;
}

int64_t SelfIntersectionIndex::count(int threads) const {
  return static_cast<int64_t>(pairs(threads).size());
}

const FacePairs& SelfIntersectionIndex::refit_pairs(const TriMesh& mesh, int threads) {
  std::vector<char> moved(points_.size(), 0);
  bool any_moved = false;
  for (auto v : mesh.vertices())
    if (points_[static_cast<size_t>(v.idx())] != mesh.point(v)) {
      moved[static_cast<size_t>(v.idx())] = 1;
      any_moved = true;
    }
  if (have_pairs_ && !any_moved) return pairs_;
  refit(mesh);
  std::vector<char> dirty(faces_.size(), 0);
  std::vector<int> dirty_faces;
  for (const int f : order_) {
    const auto& c = faces_[static_cast<size_t>(f)];
    if (moved[static_cast<size_t>(c[0])] || moved[static_cast<size_t>(c[1])] || moved[static_cast<size_t>(c[2])]) {
      dirty[static_cast<size_t>(f)] = 1;
      dirty_faces.push_back(f);
    }
  }
  if (!have_pairs_ || 4 * dirty_faces.size() > order_.size()) {
    pairs_ = pairs(threads);
    have_pairs_ = true;
    return pairs_;
  }
  // A pair with a moved face is found from that face (from the lower one when both moved).
  constexpr int64_t kChunk = 256;  // fixed chunks joined in order: the same for any threads
  const auto n = static_cast<int64_t>(dirty_faces.size());
  std::vector<FacePairs> parts(static_cast<size_t>((n + kChunk - 1) / kChunk));
  parallel_chunks(n, threads, kChunk, [&](int64_t b, int64_t e, int) {
    FacePairs& part = parts[static_cast<size_t>(b / kChunk)];
    for (int64_t i = b; i < e; ++i) {
      const int f = dirty_faces[static_cast<size_t>(i)];
      const TriangleRef t = triangle(FaceHandle(f));
      visit_overlapping(boxes_[static_cast<size_t>(f)], [&](int g) {
        if (g != f && (!dirty[static_cast<size_t>(g)] || f < g) && triangles_intersect(t, triangle(FaceHandle(g))))
          part.emplace_back(FaceHandle(std::min(f, g)), FaceHandle(std::max(f, g)));
        return false;
      });
    }
  });
  std::erase_if(pairs_, [&](const auto& p) {
    return dirty[static_cast<size_t>(p.first.idx())] || dirty[static_cast<size_t>(p.second.idx())];
  });
  for (auto& p : parts) pairs_.insert(pairs_.end(), p.begin(), p.end());
  std::sort(pairs_.begin(), pairs_.end());
  return pairs_;
}

FacePairs self_intersecting_pairs(const TriMesh& mesh, int threads) {
  return SelfIntersectionIndex(mesh).pairs(threads);
}

int64_t count_self_intersections(const TriMesh& mesh, int threads) {
  return SelfIntersectionIndex(mesh).count(threads);
}

}  // namespace remesh::quality

#pragma once
/// @file intersection_guard.h
/// The self-intersection guard of local operations [ours]: a uniform grid over the face boxes
/// of a mesh that follows the mesh as operations change it, and answers, exactly
/// (self_intersection.h), whether the triangles an operation would make intersect a face of the
/// mesh that the operation keeps. Splits, contractions, flips and vertex moves ask it before
/// they change the mesh, and tell it the faces they changed after.
///
/// The faces at construction are counting-sorted into a dense grid over their bounding box;
/// faces updated since go into a hashed grid of their cells, inside or outside that box. On the
/// 100k lat-long sphere (bench/quality_bench) construction went 18.4 -> 14.1 ms and a flip
/// query for every edge 706 -> 612 ms against one hashed grid for all.
///
/// Faces are found by index: valid while the mesh is not garbage-collected (rebuild the guard
/// after). A face moved since it was inserted keeps its old cells as well as its new ones, which
/// costs time, never an answer; but every changed face must be updated before the next query,
/// since a face's box, kept from its last insertion, decides whether the exact test runs.

#include <cstdint>
#include <span>
#include <unordered_map>
#include <vector>

#include "core/mesh/tri_mesh.h"
#include "core/quality/self_intersection.h"

namespace remesh::quality {

class IntersectionGuard {
 public:
  using Key = int64_t;  ///< a grid cell (hashed)
  struct Box {  ///< an axis-aligned box
    Vec3 lo, hi;
  };
  /// Grid cells of `cell` (0 = twice the mean edge length; doubled until the dense grid has
  /// at most 8 cells a face) over every face of `mesh`.
  explicit IntersectionGuard(const TriMesh& mesh, double cell = 0);

  /// Whether one of `proposed` intersects a live face of the mesh other than those in
  /// `replaced`, or two of `proposed` intersect each other (by the vertex-sharing rules of
  /// self_intersection.h, so the triangles of one fan meet only where they should).
  bool intersects(std::span<const TriangleRef> proposed, std::span<const FaceHandle> replaced) const;
  /// Whether `proposed` would make more intersecting pairs than the faces `replaced` make now
  /// (with the rest of the mesh and among themselves): where the mesh has none it is
  /// intersects(); where the input itself intersects, a change there may keep its pairs.
  bool adds_intersections(std::span<const TriangleRef> proposed,
                          std::span<const FaceHandle> replaced) const;

  /// (Re)inserts the faces at their current positions (new faces, moved faces).
  void update(std::span<const FaceHandle> faces);
  void update(FaceHandle f) { update(std::span<const FaceHandle>(&f, 1)); }

 private:
  /// Intersecting pairs of `proposed` with the live faces not in `replaced` and among
  /// themselves, counted up to limit + 1.
  int64_t hits(std::span<const TriangleRef> proposed, std::span<const FaceHandle> replaced,
               int64_t limit) const;
  /// The cells [a, b] (per axis) of a box; big: over kMaxCellsPerFace of them, or not finite.
  struct CellRange {
    int64_t a[3] = {0, 0, 0}, b[3] = {0, 0, 0};
    bool big = false;
  };
  CellRange cells_of(const Vec3& lo, const Vec3& hi) const;
  template <class Fn>
  static void for_each_cell(const CellRange& r, Fn&& fn) {
    for (int64_t i = r.a[0]; i <= r.b[0]; ++i)
      for (int64_t j = r.a[1]; j <= r.b[1]; ++j)
        for (int64_t k = r.a[2]; k <= r.b[2]; ++k) fn(i, j, k);
  }
  Key key(int64_t i, int64_t j, int64_t k) const;
  /// Cell (i, j, k)'s index in the dense grid, or -1 outside it.
  int64_t dense(int64_t i, int64_t j, int64_t k) const;
  void insert(FaceHandle f);

  const TriMesh* mesh_;
  double cell_ = 1;
  /// The faces at construction, in a dense grid over their cells (counting-sorted: one pass
  /// to count, one to fill, no hashing): cell c lists ids_[start_[c], start_[c + 1]).
  int64_t lo_[3] = {0, 0, 0}, dims_[3] = {0, 0, 0};
  std::vector<int> start_;
  std::vector<int> ids_;
  /// Faces inserted since, by hashed cell (their old entries stay: the boxes skip them).
  std::unordered_map<Key, std::vector<int>> inserted_;
  std::vector<int> big_;  ///< faces over kMaxCellsPerFace cells: every query's candidates
  /// Per face: its box when last inserted (tested before the face's triangle is gathered from
  /// the mesh, which most candidates never need).
  std::vector<Box> boxes_;
  mutable std::vector<uint32_t> stamp_;  ///< per face: the query that saw it last
  mutable uint32_t query_ = 0;
};

}  // namespace remesh::quality

namespace remesh::quality {

/// Folded faces (folded_faces' rule: a face against the normals of the other faces sharing a
/// vertex with it) among the faces whose status a local change can alter, before and after the
/// change that replaces the faces `replaced` by the triangles `made` (vertex indices as in
/// TriangleRef; a new vertex takes an index >= mesh.n_vertices()). Positions of vertices not
/// in `made` must be unchanged by the change. Cost: linear in the valences around it.
struct FoldChange {
  int before = 0, after = 0;
};
FoldChange fold_change(const TriMesh& mesh, std::span<const FaceHandle> replaced,
                       std::span<const TriangleRef> made);

}  // namespace remesh::quality

#pragma once
/// @file intersection_guard.h
/// The self-intersection guard of local operations [ours]: a uniform grid over the face boxes
/// of a mesh that follows the mesh as operations change it, and answers, exactly
/// (self_intersection.h), whether the triangles an operation would make intersect a face of the
/// mesh that the operation keeps. Splits, contractions, flips and vertex moves ask it before
/// they change the mesh, and tell it the faces they changed after.
///
/// Faces are found by index: valid while the mesh is not garbage-collected (rebuild the guard
/// after). A face moved since it was inserted keeps its old cells until update(), which costs
/// time, never an answer; but every changed face must be updated before the next query, since
/// a face's box, kept from its last insertion, decides whether the exact test runs.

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
  /// Grid cells of `cell` (0 = twice the mean edge length) over every face of `mesh`.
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
  Key key(int64_t i, int64_t j, int64_t k) const;
  void cells_of(const Vec3& lo, const Vec3& hi, std::vector<Key>& out) const;
  void insert(FaceHandle f);

  const TriMesh* mesh_;
  double cell_ = 1;
  std::unordered_map<Key, std::vector<int>> grid_;
  /// Per face: its box when last inserted (tested before the face's triangle is gathered from
  /// the mesh, which most candidates never need).
  std::vector<Box> boxes_;
  std::vector<Key> insert_keys_;  ///< insert()'s cells (kept: one allocation, not one a face)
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

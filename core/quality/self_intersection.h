#pragma once
/// @file self_intersection.h
/// Self-intersections of a triangle mesh, decided exactly: a pair of faces intersects or not
/// according to the signs of orient3d and orient2d (core/quality/predicates.h) alone, so the
/// answer holds for the double coordinates as given, coplanar and touching cases included.
///
/// When two faces intersect (faces are closed point sets, vertices identified by handle):
/// - no shared vertex: the two triangles have a common point (touching counts);
/// - one shared vertex v: they have a common point other than v;
/// - a shared edge uw: they have a common point off the segment [u, w], i.e. they are
///   coplanar and folded onto each other (the opposite vertices on the same side of uw);
/// - the same three vertices: always (the faces coincide).
/// A degenerate face (collinear corners, decided exactly) is the segment or point its corners
/// span and follows the same rules; with a shared edge uw such a face lies on the line uw, so
/// it intersects the other face only when that one is degenerate too and both extend beyond
/// the same end of [u, w] (u and w at one position: the shared-vertex rule at that point).
/// Distinct vertices at the same position are distinct: faces meeting only there touch, and
/// intersect (unwelded seams count).
/// Exact within the coordinate range of predicates.h (0 or magnitudes in [2^-248, 2^300]).

#include <array>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::quality {

/// A triangle to test: its corner points and, per corner, the index of the mesh vertex it is
/// (-1 for a point that is no mesh vertex). Corners with the same non-negative index are the
/// same vertex (the sharing rules above) and must have the same point.
struct TriangleRef {
  std::array<Vec3, 3> points;
  std::array<int, 3> vertices{-1, -1, -1};
};

/// Whether two triangles intersect under the rules of this file (symmetric, exact).
bool triangles_intersect(const TriangleRef& a, const TriangleRef& b);

/// The triangle of a face: its points and vertex indices.
TriangleRef face_triangle(const TriMesh& mesh, FaceHandle f);

/// Whether two distinct faces of the mesh intersect (triangles_intersect of their triangles).
bool faces_intersect(const TriMesh& mesh, FaceHandle f, FaceHandle g);

/// Intersecting face pairs (f, g), f.idx() < g.idx(), in increasing (f, g) order.
using FacePairs = std::vector<std::pair<FaceHandle, FaceHandle>>;

/// A bounding-volume hierarchy over the face boxes of a mesh (median splits, built in
/// O(n log n)), with exact intersection queries. It holds a copy of the vertex positions and
/// faces as they were at construction: rebuild it after the mesh changes. Deleted faces are
/// left out. All queries are const and safe to call from many threads.
/// A query costs O(log n) plus the faces whose boxes meet the query's box. pairs() joins the
/// hierarchy with itself (node pairs whose boxes meet, down to leaf pairs), so it costs about
/// the overlapping box pairs: quadratic only where most boxes overlap (say thousands of faces
/// crossing one spot).
class SelfIntersectionIndex {
 public:
  explicit SelfIntersectionIndex(const TriMesh& mesh);

  /// Takes the mesh's current vertex positions and refits the boxes bottom up, keeping the
  /// hierarchy: O(n) instead of a rebuild's O(n log n). The queries stay exact; only their
  /// speed depends on how far the vertices moved since the build.
  /// @pre the mesh has the faces (and deleted faces) it had at construction.
  void refit(const TriMesh& mesh);

  /// Faces of the mesh (not listed in `ignore`) that intersect t, in increasing index order.
  std::vector<FaceHandle> intersecting_faces(const TriangleRef& t,
                                             std::span<const FaceHandle> ignore = {}) const;
  /// Whether t intersects a face of the mesh not listed in `ignore` (stops at the first).
  bool intersects_any(const TriangleRef& t, std::span<const FaceHandle> ignore = {}) const;
  /// Whether face f intersects another face of the mesh (false for a deleted face).
  bool face_intersects_any(FaceHandle f) const;
  /// Whether some face of `faces` intersects another face of the mesh (one of `faces` or not).
  bool faces_intersect_any(std::span<const FaceHandle> faces) const;

  /// Every intersecting pair; the same for every thread count (0 = the default, resolve_threads).
  FacePairs pairs(int threads = 0) const;
  /// The number of intersecting pairs.
  int64_t count(int threads = 0) const;
  /// refit(mesh), then pairs(threads) at the new positions: the same pairs, found with less
  /// work when few vertices moved since the previous call. Pairs of two faces whose vertices
  /// all kept their positions are kept from that call; each face with a moved vertex is tested
  /// against the faces its box meets. The first call, and any where more than a quarter of
  /// the faces have a moved vertex, join the whole hierarchy.
  /// @pre as for refit.
  const FacePairs& refit_pairs(const TriMesh& mesh, int threads = 0);

  /// The triangle of face f as the index holds it. @pre f a face of the mesh, not deleted.
  TriangleRef triangle(FaceHandle f) const;

 private:
  struct Box {
    Vec3 lo, hi;
  };
  struct Node {
    Box box;
    int begin = 0, end = 0;    ///< the faces order_[begin, end) below the node
    int left = -1, right = -1;  ///< children (-1 for a leaf)
  };
  /// Builds node `id` over order_[begin, end) and its subtree (ids in preorder from id);
  /// returns one past the subtree's last id.
  int build(int id, int begin, int end, int depth);
  /// Calls visit(face index) for every face whose box meets `box` until visit returns true;
  /// returns whether one did.
  template <class Visit>
  bool visit_overlapping(const Box& box, Visit&& visit) const;
  /// Appends the intersecting pairs of faces below nodes a and b (a == b: within one node).
  void join(int a, int b, FacePairs& out) const;
  /// The same for two leaves (the same leaf: its pairs within).
  void leaf_pairs(const Node& a, const Node& b, FacePairs& out) const;

  std::vector<Vec3> points_;                ///< vertex positions by vertex index
  std::vector<std::array<int, 3>> faces_;   ///< vertex indices by face index (-1: deleted)
  std::vector<Box> boxes_;                  ///< face boxes by face index
  std::vector<int> order_;                  ///< live face indices, in leaf order
  std::vector<Node> nodes_;                 ///< nodes_[0] the root (when there are faces)
  FacePairs pairs_;                         ///< refit_pairs' result at points_
  bool have_pairs_ = false;                 ///< whether pairs_ was computed
};

/// Every intersecting face pair of the mesh (through a SelfIntersectionIndex).
FacePairs self_intersecting_pairs(const TriMesh& mesh, int threads = 0);

/// The number of intersecting face pairs of the mesh.
int64_t count_self_intersections(const TriMesh& mesh, int threads = 0);

}  // namespace remesh::quality

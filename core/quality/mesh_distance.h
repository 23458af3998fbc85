#pragma once
/// @file mesh_distance.h
/// Distances from points to a triangle mesh: exact point-triangle distances, the triangles
/// bucketed in a uniform grid of cells twice the search radius. The adapt stage uses it
/// to check that an adapted state still covers the input (a cut tip or a lost part is not
/// seen from the output's side); the real-mesh tests measure both directions with it.

#include <array>
#include <span>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::quality {

/// Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

/// Distances to the faces of one mesh (copied: the mesh may change afterwards), searched
/// within `radius` of the query point.
class MeshDistance {
 public:
  MeshDistance(const TriMesh& mesh, double radius);
  /// Distance of p to the mesh, or +infinity when no face is within the radius.
  double operator()(const Vec3& p) const;
  /// Largest distance of the mesh's vertices to this mesh (infinity: some beyond the radius).
  double max_from_vertices(const TriMesh& other) const;
  /// Whether p is within the radius of the mesh: stops at the first face that is (the cell of
  /// p first), so it costs a few point-triangle distances where max_from_vertices costs all
  /// those of 27 cells.
  bool within(const Vec3& p) const;
  /// Whether every vertex of `other` (on a face) is within the radius of this mesh.
  bool covers(const TriMesh& other) const;
  /// The vertices of `other` (on a face) beyond the radius of this mesh, at most `limit`.
  std::vector<Vec3> uncovered(const TriMesh& other, size_t limit) const;

 private:
  std::array<long, 3> cell(const Vec3& p) const;
  /// The faces listed in the cell c (those whose bounding box meets it).
  std::span<const int> faces_in(const std::array<long, 3>& c) const;
  /// Cells of kCellRadii radii: a triangle about as large as the radius (the adapt stage's
  /// case) meets 1-2 cells instead of 4-8, and a query's 8 cells are few faces each.
  static constexpr double kCellRadii = 2;
  double radius_, cell_;
  std::vector<std::array<Vec3, 3>> tris_;
  /// The grid, compressed: the sorted keys of the cells that hold faces, and for key i the
  /// faces ids_[start_[i] .. start_[i + 1]) (one sort instead of a hash map of vectors: the
  /// adapt stage builds one per pass).
  std::vector<long long> keys_;
  std::vector<int> start_, ids_;
};

}  // namespace remesh::quality

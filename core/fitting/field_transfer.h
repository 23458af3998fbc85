#pragma once
/// @file field_transfer.h
/// Per-vertex fields of a mesh (colours, texture coordinates, normals: core/mesh/attributes.h)
/// at other points of its surface, to the order of the surface itself (docs/ALGORITHMS.md
/// §2.5). Every vertex j of the reference gets, per channel, a weighted least-squares
/// polynomial of degree d in the coordinates (u, v) of its own fitting frame, over the same
/// stencil ring as its geometry fit, through its own value (interpolatory): f_j(u, v). A point
/// x of the reconstruction is located on the reference (face, barycentrics b) and gets
/// sum_i b_i f_{t_i}(u_i(x), v_i(x)), the WALF blend of the three fits of its face. For a
/// smooth field the error is O(h^(d+1)), like the positions; barycentric interpolation of the
/// faceted input, or closest-point transfer, is O(h^2). With one-sided fits (FitOptions::
/// one_sided) a point on one side of a crease blends that side's fits only.
///
/// A point at exactly the position of a reference vertex gets that vertex's values unchanged
/// (bit for bit), so vertices no stage moved keep what the file had. Colours are clamped to
/// [0, 1]; normals are normalized.

#include <memory>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/attributes.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {

class FieldTransfer {
 public:
  /// @param reference the WALF of the mesh the fields belong to (its frames, rings and
  ///        degree are used; with one-sided fits its cut mesh's copies share their vertex's
  ///        values).
  /// @param fields one row per vertex of the mesh `reference` was built from.
  /// @throws InvalidInput when the row count is not the reference's vertex count.
  FieldTransfer(const SurfaceFitter& reference, const VertexFields& fields, int threads = 0);
  /// Fields given per vertex of reference.mesh() itself (with one-sided fits, the cut mesh:
  /// each copy of a vertex on a seam its own side's values), for at_from: per-corner data
  /// such as texture coordinates with seams.
  struct PerCopy {};
  FieldTransfer(const SurfaceFitter& reference, const VertexFields& fields, int threads, PerCopy);
  ~FieldTransfer();
  FieldTransfer(const FieldTransfer&) = delete;
  FieldTransfer& operator=(const FieldTransfer&) = delete;

  /// The fields at every vertex of `mesh` (points on or near the reference's surface).
  VertexFields at_vertices(const TriMesh& mesh) const;
  /// The fields at one point (values: fields().channels() doubles).
  void at(const Vec3& x, double* values) const;
  /// The fields at one point located from triangle `start` of the reference's mesh
  /// (SurfaceFitter::locate_from): a point on a seam gets the values of start's side. A point
  /// at exactly a vertex of the triangle reached gets that vertex's values.
  void at_from(const Vec3& x, FaceHandle start, double* values) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace remesh::fitting

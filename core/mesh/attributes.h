#pragma once
/// @file attributes.h
/// Per-vertex attributes a mesh carries besides its positions: RGBA colours, texture
/// coordinates (one UV per vertex) and normals. They are held as OpenMesh's standard vertex
/// properties of TriMesh: vertex_colors (OpenMesh::Vec4f, RGBA in [0, 1]; a file's 8-bit
/// channels are c / 255), vertex_texcoords2D (Eigen::Vector2d) and vertex_normals
/// (Eigen::Vector3d). A reader requests the ones its file has, a writer writes the ones the mesh
/// has, and the pipeline carries them through remeshing at high order
/// (core/fitting/field_transfer.h). VertexFields is the same data as plain arrays.

#include <cstddef>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh {

/// The per-vertex attributes of a mesh as one row-major array: n rows of channels() values,
/// [r g b a] (colour), then [u v] (uv), then [nx ny nz] (normal), each group present or not.
struct VertexFields {
  bool color = false;
  bool uv = false;
  bool normal = false;
  std::vector<double> values;

  int channels() const { return (color ? 4 : 0) + (uv ? 2 : 0) + (normal ? 3 : 0); }
  bool empty() const { return channels() == 0; }
  /// Rows (vertices); 0 when empty().
  size_t size() const { return empty() ? 0 : values.size() / static_cast<size_t>(channels()); }
  /// Column of the first colour, uv and normal channel (-1 when absent).
  int color_column() const { return color ? 0 : -1; }
  int uv_column() const { return uv ? (color ? 4 : 0) : -1; }
  int normal_column() const { return normal ? (color ? 4 : 0) + (uv ? 2 : 0) : -1; }
  double* row(size_t v) { return values.data() + v * static_cast<size_t>(channels()); }
  const double* row(size_t v) const { return values.data() + v * static_cast<size_t>(channels()); }
};

/// The attributes `mesh` has (its requested colour, texcoord2D and normal vertex properties).
VertexFields vertex_fields(const TriMesh& mesh);
/// Requests the properties `fields` has and sets them; releases those it has not.
/// @throws InvalidInput when fields.size() differs from mesh.n_vertices() (and fields has any).
void set_vertex_fields(TriMesh& mesh, const VertexFields& fields);
/// Releases every attribute property (positions only).
void drop_vertex_fields(TriMesh& mesh);
/// Whether the mesh has any attribute.
bool has_vertex_fields(const TriMesh& mesh);

/// The fields of `points` (fields.size() == points.size()) for the vertices of `to`, each
/// taken from the first point at exactly its position: for a mesh built from those points by a
/// step that keeps positions but renumbers, welds or splits vertices (repair, a decoder's
/// welding). A vertex of `to` at no such position gets the fields of the nearest point.
VertexFields fields_by_position(const VertexFields& fields, const std::vector<Vec3>& points,
                                const TriMesh& to);

/// Colours that came from 8-bit channels: every channel of every row is k / 255 to float
/// precision (writers then write 8-bit channels again, exactly).
bool colors_are_8bit(const VertexFields& fields);

}  // namespace remesh

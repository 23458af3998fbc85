#pragma once
/// @file attributes.h
/// Per-vertex attributes a mesh carries besides its positions: RGBA colours, texture
/// coordinates (one UV per vertex) and normals. They are held as OpenMesh's standard vertex
/// properties of TriMesh: vertex_colors (OpenMesh::Vec4f, RGBA in [0, 1]; a file's 8-bit
/// channels are c / 255), vertex_texcoords2D (Eigen::Vector2d) and vertex_normals
/// (Eigen::Vector3d). A reader requests the ones its file has, a writer writes the ones the mesh
/// has, and the pipeline carries them through remeshing at high order
/// (core/fitting/field_transfer.h). VertexFields is the same data as plain arrays.

#include <array>
#include <cstddef>
#include <memory>
#include <string>
#include <utility>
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
/// Requests the vertex properties `fields` has and sets them; releases those it has not
/// (corner UVs, face groups and the material library are left as they are).
/// @throws InvalidInput when fields.size() differs from mesh.n_vertices() (and fields has any).
void set_vertex_fields(TriMesh& mesh, const VertexFields& fields);
/// Releases every attribute property (positions only): the vertex fields, and also corner
/// UVs, face groups and the material library.
void drop_vertex_fields(TriMesh& mesh);
/// Whether the mesh has any attribute.
bool has_vertex_fields(const TriMesh& mesh);

/// The fields of `points` (fields.size() == points.size()) for the vertices of `to`, each
/// taken from the first point at exactly its position: for a mesh built from those points by a
/// step that keeps positions but renumbers, welds or splits vertices (repair, a decoder's
/// welding). A vertex of `to` at no such position gets the fields of the nearest point.
VertexFields fields_by_position(const VertexFields& fields, const std::vector<Vec3>& points,
                                const TriMesh& to);

// ---- Per-corner texture coordinates, face groups and materials ----------------------------
//
// Texture coordinates with seams are per corner: OpenMesh's halfedge_texcoords2D, the value of
// halfedge h (not a boundary halfedge) being the UV of the corner of face(h) at to_vertex(h).
// A mesh with corner UVs has no vertex UVs. An edge whose two faces have different UVs at one
// of its ends is a UV seam. Face groups (OBJ `usemtl`, glTF materials) are the face property
// "remesh:group" (int, an index into MaterialLibrary::names, -1 = none); what a writer needs to
// write the materials again (OBJ: the mtllib statement; glTF: the materials, textures,
// samplers and images of the source) is a MaterialLibrary, a mesh property
// "remesh:materials". Seams and borders between groups are feature edges of a job.

/// What a file said about its materials, kept for the writer of the same format.
struct MaterialLibrary {
  std::vector<std::string> names;  ///< group g's name (OBJ usemtl; glTF material name)
  std::string obj_mtllib;          ///< OBJ: the argument of the mtllib statement ("" = none)
  /// glTF: the source's "materials", "textures", "samplers" and "images" arrays as one JSON
  /// object {"materials": [...], ...} (group g = material g; an image's bufferView is replaced
  /// by an index into gltf_images; "extensionsUsed" lists the material and texture extensions
  /// they use), "" = none.
  std::string gltf_json;
  std::vector<std::string> gltf_images;  ///< image bytes (PNG, JPEG, ...), in image order
  std::vector<std::string> gltf_image_mime;
};

bool has_corner_uvs(const TriMesh& mesh);
/// The corner UVs of every face, in face-vertex (fv_range) order; empty when none.
std::vector<std::array<Eigen::Vector2d, 3>> corner_uvs(const TriMesh& mesh);
/// Requests halfedge_texcoords2D and sets them (uvs.size() == n_faces, fv order); empty uvs
/// releases them. @throws InvalidInput on a size mismatch.
void set_corner_uvs(TriMesh& mesh, const std::vector<std::array<Eigen::Vector2d, 3>>& uvs);

bool has_face_groups(const TriMesh& mesh);
/// Group of every face (-1 = none); empty when the mesh has none.
std::vector<int> face_groups(const TriMesh& mesh);
/// Adds (or replaces) the property; empty `groups` removes it. @throws InvalidInput on a size
/// mismatch.
void set_face_groups(TriMesh& mesh, const std::vector<int>& groups);

/// The mesh's material library, or nullptr.
std::shared_ptr<const MaterialLibrary> material_library(const TriMesh& mesh);
/// Sets (nullptr: removes) the material library.
void set_material_library(TriMesh& mesh, std::shared_ptr<const MaterialLibrary> library);

/// Edges between faces of different groups, and UV seams, as vertex index pairs (each once).
std::vector<std::pair<int, int>> attribute_border_edges(const TriMesh& mesh);
/// The same for a mesh whose corner UVs and face groups are held apart from it: `uvs` as
/// corner_uvs() gives them and `groups` as face_groups() does (either empty: none), one entry
/// per face of `mesh`.
std::vector<std::pair<int, int>> attribute_border_edges(
    const TriMesh& mesh, const std::vector<std::array<Eigen::Vector2d, 3>>& uvs,
    const std::vector<int>& groups);

/// The 8-bit value nearest to colour channel `c`: k / 255 in float precision, k = round(255 c)
/// (not clamped).
float round_to_8bit(double c);
/// Colours that came from 8-bit channels: every channel of every row is, in float precision,
/// in [0, 1] and its own round_to_8bit (writers then write 8-bit channels again, exactly).
bool colors_are_8bit(const VertexFields& fields);

}  // namespace remesh

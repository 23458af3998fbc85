#pragma once
/// @file mesh_builder.h
/// Internal to core/io: the checked "triangle soup -> TriMesh" step shared by all decoders,
/// and the per-format decode/encode entry points that mesh_io.cpp dispatches to.

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/mesh/attributes.h"

namespace remesh::io::detail {

using Triangles = std::vector<std::array<int, 3>>;

/// Location of triangle t for messages, e.g. "OBJ line 12: face 7" or "PLY face 7".
using WhereFn = std::function<std::string(size_t t)>;

/// @throws LimitExceeded when n_vertices / n_faces exceed the options' limits.
void check_limits(int64_t n_vertices, int64_t n_faces, const DecodeOptions& options,
                  std::string_view format);

/// Polygons that were fan-triangulated: polygon p has corners[offsets[p] .. offsets[p+1]) and
/// produced triangles first_triangle[p] .. first_triangle[p] + size - 3, in fan order from
/// its first corner.
struct Polygons {
  std::vector<int> corners;
  std::vector<size_t> offsets{0};
  std::vector<size_t> first_triangle;
  void add(const int* c, size_t k, size_t first) {
    corners.insert(corners.end(), c, c + k);
    offsets.push_back(corners.size());
    first_triangle.push_back(first);
  }
};

/// Builds a TriMesh from points and triangles (0-based indices).
/// The half-edge structure is built in bulk (edges paired through per-vertex buckets, ~2x
/// faster than add_face per face); anything unusual (non-manifold edge or vertex, several
/// boundary fans at a vertex, orientation clash) falls back to add_face per face, which
/// either copes or names the face.
/// When a triangle of a fan-triangulated polygon cannot be added, the polygon is re-fanned
/// from each of its other corners in turn (a fan's diagonal can coincide with an existing
/// edge, as in suzanne.obj) before giving up.
/// @param index_base added to indices in messages (1 for OBJ).
/// @param polygons the fan-triangulated polygons, or nullptr.
/// The caller rejects an empty triangle list first (with its own message).
/// @throws InvalidInput (index out of range, repeated index),
///         TopologyError (face not addable as a 2-manifold), both prefixed with where(t).
/// @param repair DecodeOptions::repair: instead of refusing, repair (core/mesh/repair.h) and
///        record it in report->repair; indices out of range are still refused.
TriMesh build_mesh(const std::vector<Vec3>& points, const Triangles& triangles,
                   const WhereFn& where, int index_base, DecodeReport* report,
                   const Polygons* polygons = nullptr, bool repair = false);

/// Sets `fields` (empty, or one row per point of `points`) on `mesh`, which build_mesh made
/// from `points`: by index when the mesh's vertices are those points in order (build_mesh
/// without repair keeps them), else by position (fields_by_position: repair and welding
/// renumber, merge or split vertices but keep positions; merged points keep the first one's).
void attach_fields(TriMesh& mesh, const VertexFields& fields, const std::vector<Vec3>& points);

/// Where each face corner of `mesh` (which build_mesh made from points / triangles) came from:
/// origins[f][i] = 3 * t + c when corner i (fv order) of face f is corner c of triangles[t],
/// -1 when no triangle has a corner at its position. By index when build_mesh kept the points
/// and triangles in order (the strict build, vertex rotation allowed); else (repair drops,
/// reorders, flips, duplicates faces and welds vertices; a polygon re-fanned) by position: the
/// source corner at the corner's position whose triangle shares the most positions with the
/// face (the first such triangle on a tie), so that a face keeps its own triangle's corners.
std::vector<std::array<int, 3>> face_origins(const TriMesh& mesh, const std::vector<Vec3>& points,
                                             const Triangles& triangles);

/// Sets corner UVs and face groups on `mesh` from per-triangle data of the soup it was built
/// from (face_origins): corner_uv (3 per triangle, empty = none) and group (1 per triangle,
/// empty = none). A corner with no origin gets UV (0, 0), a face with none group -1.
void attach_face_data(TriMesh& mesh, const std::vector<Vec3>& points, const Triangles& triangles,
                      const std::vector<Eigen::Vector2d>& corner_uv, const std::vector<int>& group);

/// @throws InvalidInput if the mesh has deleted elements (garbage_collection() first).
void require_no_deleted(const TriMesh& mesh);

/// Disables OpenMesh's omlog/omout/omerr streams once per process (they print to
/// stdout/stderr; our exceptions carry the information instead).
void silence_openmesh();

TriMesh decode_obj(std::string_view bytes, const DecodeOptions& options, DecodeReport* report);
std::string encode_obj(const TriMesh& mesh);

TriMesh decode_draco(std::string_view bytes, const DecodeOptions& options, DecodeReport* report);
std::string encode_draco(const TriMesh& mesh, const EncodeOptions& options);

/// glTF 2.0: .glb or .gltf in (gltf_format.cpp, through gltf_tinygltf.cpp), .glb out
/// (gltf_writer.cpp).
TriMesh decode_glb(std::string_view bytes, const DecodeOptions& options, DecodeReport* report);
std::string encode_glb(const TriMesh& mesh, const EncodeOptions& options);

/// PLY, OFF, STL through OpenMesh's readers/writers.
TriMesh decode_openmesh(std::string_view bytes, MeshFormat format, const DecodeOptions& options,
                        DecodeReport* report);
std::string encode_openmesh(const TriMesh& mesh, MeshFormat format,
                            const EncodeOptions& options);

}  // namespace remesh::io::detail

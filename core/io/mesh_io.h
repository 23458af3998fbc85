#pragma once
/// @file mesh_io.h
/// Mesh encoding and decoding, in memory (bytes <-> TriMesh) and on files.
/// Formats: OBJ (own fast reader/writer), Draco (libdraco), PLY/OFF/STL (our own readers,
/// OpenMesh's writers; see below), glTF 2.0 (tinygltf; see below). Every decoder rejects what a 2-manifold
/// half-edge mesh cannot represent with InvalidInput/TopologyError naming the element (OBJ: the
/// line number).
///
/// Per-vertex attributes (core/mesh/attributes.h: colours, one UV and one normal per vertex)
/// are read into the mesh's vertex properties where the file has them for every vertex, and
/// written where the mesh has them (OBJ, PLY, plain glTF); corner UVs, face groups and the
/// material library are read and written by OBJ and glTF (below); what a reader cannot keep per vertex is dropped
/// with a line in DecodeReport::warnings. With DecodeOptions::repair (or STL welding) they
/// follow the positions (fields_by_position: welded points keep the first point's values).
///
/// OBJ: `v` and `f` (forms `v`, `v/vt`, `v//vn`, `v/vt/vn`, negative = relative indices) are
/// read; polygons are fan-triangulated (counted in DecodeReport); `vp o g s p` and unknown
/// statements are ignored; CRLF and a missing final newline are accepted.
/// Attributes: `v x y z r g b [a]` colours (3 or 4 numbers after the position, read as float;
/// kept only when every `v` has one), `vt u [v [w]]` and `vn x y z`, given to the vertices their
/// face corners reference: kept when every corner of every face has one and no vertex is
/// referenced with two different values; a vertex no face references gets UV (0, 0), normal
/// (0, 0, 0). UVs with seams (a vertex referenced with two different vt values) are read as
/// corner UVs instead (attributes.h; each triangle's corners get their own vt, a polygon's fan
/// triangles their corners'), and the mesh has no vertex UVs; normal creases drop all normals
/// with a warning. `usemtl NAME` (the rest of the line) puts the faces after it in face group
/// NAME (groups numbered in order of first use, MaterialLibrary::names; faces before any
/// usemtl, or after a bare `usemtl`, are in none, -1); `mtllib FILE` is kept as
/// MaterialLibrary::obj_mtllib; the library is set when the file has either statement. With
/// repair, corner UVs and groups follow their faces (by index when the faces are kept in
/// order, else by the corner positions: face_origins in mesh_builder.h). vt/vn indices 0 or
/// out of range are refused naming the line. Written: `mtllib` (the library's), `v x y z r g b`
/// (the float channels' shortest form; alpha is not written), one `vt` / `vn` per vertex
/// (shortest doubles) or, for corner UVs, one `vt` per distinct corner value, and faces
/// `f a/a/a`, `f a/a`, `f a//a`, `f a/t[/a]`, in mesh order, a `usemtl NAME` line before each
/// run of faces of one group (a bare `usemtl` before faces of none after a group; a group
/// without a name in the library is written `group<g>`): all read back bit-exact (group
/// names in order of first use; corner UVs without any seam read back as the same vertex UVs).
/// A line ending with a backslash continues its statement on the next line (a long `f` or
/// `v` wrapped); messages name the line the statement starts on.
/// Vertices are kept in file order, also unreferenced ones (counted as isolated_vertices).
/// Written OBJ uses the shortest decimal that reads back as the same double (exact round trip).
///
/// Draco note: edgebreaker encoding may drop degenerate faces and reorders vertices and
/// faces; compute metrics on the decoded mesh and never compare by index across a round trip.
/// Draco is written with positions only (a mesh's attributes and materials are ignored), and
/// read with positions only. glTF with EncodeOptions::glb_draco is Draco-compressed only for a
/// mesh without attributes: one with colours, UVs, normals, groups or materials is written
/// plain, so that none of them is lost.
/// Draco stores positions as float32 (positions only are written): "lossless"
/// (draco_quantization_bits = 0) means exact at float32, and decoding yields the doubles of
/// those float values. With q bits the error per axis is at most half a step,
/// 0.5 * extent / (2^q - 1). Draco point clouds are rejected (not a triangle mesh).
///
/// PLY/OFF/STL are parsed by our own readers (PLY ascii and binary, any elements/properties,
/// vertex x y z and face vertex_indices used, and the vertex attributes below; OFF ascii, 3D, one vertex/face per line, the
/// counts after the keyword on its line (`OFF 8 6 12`, also `OFF8 6 12`) or on the next; STL
/// binary (84 + 50 n bytes exactly) and ascii; float32 positions for STL) into a polygon soup,
/// header counts checked against the limits and the input size before anything is allocated,
/// and then built with the same checks as OBJ. OpenMesh writes them. STL has no shared vertices:
/// exact duplicate positions are welded (counted in DecodeReport::vertices_welded).
/// PLY attributes (scalar vertex properties of any type): colour `red green blue [alpha]` (or
/// `diffuse_red` ...; integer channels are c / 255 for 8-bit types, c / 65535 for 16-bit,
/// c / (2^32 - 1) for 32-bit; float channels as they are, also outside [0, 1]), UV `u v`,
/// `s t`, `texture_u texture_v` or `texture_s texture_t`, normal `nx ny nz`; a group with some
/// channels missing is dropped with a warning, a list-typed one is refused (InvalidInput), as
/// is a non-finite value (naming the vertex); face `texcoord` lists are ignored with a warning.
/// OFF and STL attributes are not read; OFF/STL are written with positions only. A PLY of a
/// mesh with attributes is written by our own writer (OpenMesh's stores UVs as float32): float32
/// x y z as OpenMesh writes positions, uchar colours when every channel is k / 255
/// (colors_are_8bit), else float ones, alpha only when some alpha is not 1, double `u v` and
/// `nx ny nz`, so that the attributes read back bit-exact.
///
/// glTF (MeshFormat::glb): binary .glb, or JSON .gltf whose buffers are embedded data: URIs
/// (a buffer in an external file is refused: a job is the bytes of one file). Every triangle
/// primitive (TRIANGLES, TRIANGLE_STRIP, TRIANGLE_FAN; indexed by u8/u16/u32 or not;
/// interleaved, sparse, KHR_mesh_quantization or KHR_draco_mesh_compression positions) of every
/// mesh instance of the default scene (else scene 0, else every root node) is placed by its
/// node's world transform; mirrored instances have their triangles reversed; vertices are the
/// unique world positions (points split by UV or normal seams become one vertex). POINTS and
/// LINES primitives are skipped with a warning (DecodeReport::warnings). Attributes (of plain
/// primitives, and inside KHR_draco_mesh_compression bitstreams): TEXCOORD_0 as corner UVs (when every primitive has it,
/// else dropped with a warning), NORMAL (to world space by the inverse transpose, unit length)
/// and COLOR_0 (VEC3 or VEC4; float or normalized integers) as vertex normals and colours when
/// every corner at a position has the same value (else dropped with a warning); TANGENT,
/// TEXCOORD_1 and the other sets are ignored. Each primitive's material is its faces' group;
/// the document's materials, textures, samplers and images (and the material and texture
/// extensions of extensionsUsed) are kept in a MaterialLibrary (gltf_json; names = the
/// materials' names; image bytes from buffer views or data: URIs in gltf_images, external
/// images without bytes). Writing: one mesh, float32 positions (with min/max) and u16/u32
/// indices, or (EncodeOptions::glb_draco) its Draco bitstream under KHR_draco_mesh_compression.
/// A plain GLB also has the mesh's NORMAL (unit length), COLOR_0 (float RGBA in [0, 1]) and
/// TEXCOORD_0 (vertex UVs, or corner UVs with vertices split per distinct (vertex, UV)), and,
/// with a glTF material library, one primitive per face group (in order of first use) with its
/// material (none for -1 or a group past the materials), and the library's materials,
/// textures, samplers and images (each image a buffer view of the BIN chunk). A round trip
/// keeps corner UVs, groups and the library; faces come back ordered by group.
///
/// OpenMesh's log/error streams (omlog, omout, omerr) are disabled on first use of this module.

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/mesh/repair.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::io {

enum class MeshFormat { obj, draco, ply, off, stl, glb };

/// Format from a file name's extension (.obj .drc .ply .off .stl .glb, case-insensitive;
/// .gltf is MeshFormat::glb too, whose decoder reads both glTF containers).
/// @throws InvalidInput naming the path when the extension is unknown.
MeshFormat format_from_path(std::string_view path);
/// "obj", "draco", ...; and back (@throws InvalidInput on an unknown name; "drc" is accepted).
std::string_view format_name(MeshFormat f);
MeshFormat parse_format(std::string_view name);
/// Every format decode_mesh reads, in MeshFormat order (glb: the .glb and .gltf containers).
std::vector<MeshFormat> readable_formats();
/// Every format encode_mesh writes, in MeshFormat order.
std::vector<MeshFormat> writable_formats();

struct DecodeOptions {
  int64_t max_vertices = 0;  ///< refuse meshes with more vertices (0 = no limit); LimitExceeded
  int64_t max_faces = 0;     ///< refuse meshes with more faces (0 = no limit); LimitExceeded
  /// refuse OBJ/PLY/OFF polygons with more corners (0 = no limit); LimitExceeded naming the
  /// face (OBJ: the line). Fan triangulation and building are superlinear in a polygon's size.
  int64_t max_face_vertices = 65536;
  /// Repair the soup before building (core/mesh/repair.h: welding, duplicate and zero-area
  /// faces, orientation, non-manifold edges and vertices, unreferenced vertices), so that
  /// what a 2-manifold half-edge mesh cannot hold is fixed instead of refused; what was done
  /// is in DecodeReport::repair. Off: such input is refused with TopologyError, naming it.
  bool repair = false;
};

struct DecodeReport {
  int64_t polygons_triangulated = 0;  ///< OBJ faces with more than 3 vertices, fan-triangulated
  int64_t faces_read = 0;             ///< triangles after triangulation
  int64_t vertices_read = 0;          ///< vertices of the mesh (after STL welding)
  int64_t isolated_vertices = 0;      ///< vertices no face references (kept in the mesh)
  int64_t vertices_welded = 0;        ///< STL, glTF: corners merged into an equal earlier position
  RepairReport repair;                ///< with DecodeOptions::repair: what the repair did
  /// OBJ `l` polylines: consecutive vertex pairs (0-based indices of the file), the job's
  /// explicit feature edges (pipeline::JobOptions::feature_edges).
  std::vector<std::pair<int, int>> feature_edges;
  /// What the decoder read past, one line each (glTF: point and line primitives skipped,
  /// images in external files); the job reports them among its warnings.
  std::vector<std::string> warnings;
};

struct EncodeOptions {
  /// 0 = no quantization (lossless positions), else 1..30. Draco's encode time grows about 2x
  /// per bit above ~20 regardless of mesh size (0.07 s at 20, 16 s at 28, ~80 s at 30).
  int draco_quantization_bits = 0;
  int draco_compression_level = 7;  ///< 0 (fastest) .. 10 (sequential encoding)
  bool binary = true;               ///< PLY/STL binary output
  /// glTF (.glb): the mesh compressed with KHR_draco_mesh_compression (the quantization bits and
  /// level above apply); false: plain float32 positions and uint32 indices.
  bool glb_draco = true;
};

/// Decodes a mesh from bytes. Only the three typed errors below leave it: an allocation
/// failure becomes LimitExceeded ("out of memory"), any other library exception InvalidInput.
/// @throws InvalidInput (what and where), TopologyError (non-manifold / inconsistently
///         oriented face, named with its OBJ line or face number), LimitExceeded (checked
///         before the mesh arrays are allocated for OBJ; after Draco's own decode for Draco).
TriMesh decode_mesh(std::string_view bytes, MeshFormat format, const DecodeOptions& options = {},
                    DecodeReport* report = nullptr);
/// Encodes a mesh (no deleted elements) to bytes.
/// @throws InvalidInput on bad options (the parameter named) or a mesh with deleted elements.
std::string encode_mesh(const TriMesh& mesh, MeshFormat format, const EncodeOptions& options = {});

/// File wrappers: format from the extension. @throws InvalidInput (path named) on I/O errors
/// and for writing .gltf (glTF is written as .glb only); decode errors are rethrown with the
/// path prefixed (same exception type).
TriMesh read_mesh_file(const std::string& path, const DecodeOptions& options = {},
                       DecodeReport* report = nullptr);
void write_mesh_file(const TriMesh& mesh, const std::string& path,
                     const EncodeOptions& options = {});

}  // namespace remesh::io

#pragma once
/// @file mesh_io.h
/// Mesh encoding and decoding, in memory (bytes <-> TriMesh) and on files.
/// Formats: OBJ (own fast reader/writer), Draco (libdraco), PLY/OFF/STL (OpenMesh IO,
/// with our own checks). Every decoder rejects what a 2-manifold half-edge mesh cannot
/// represent with InvalidInput/TopologyError naming the element (OBJ: the line number).
///
/// Draco note: edgebreaker encoding may drop degenerate faces and reorders vertices and
/// faces; compute metrics on the decoded mesh and never compare by index across a round trip.

#include <cstdint>
#include <string>
#include <string_view>

#include "core/mesh/tri_mesh.h"

namespace remesh::io {

enum class MeshFormat { obj, draco, ply, off, stl };

/// Format from a file name's extension (.obj .drc .ply .off .stl, case-insensitive).
/// @throws InvalidInput naming the path when the extension is unknown.
MeshFormat format_from_path(std::string_view path);
/// "obj", "draco", ...; and back (@throws InvalidInput on an unknown name).
std::string_view format_name(MeshFormat f);
MeshFormat parse_format(std::string_view name);

struct DecodeOptions {
  int64_t max_vertices = 0;  ///< refuse meshes with more vertices (0 = no limit); LimitExceeded
  int64_t max_faces = 0;     ///< refuse meshes with more faces (0 = no limit); LimitExceeded
};

struct DecodeReport {
  int64_t polygons_triangulated = 0;  ///< OBJ faces with more than 3 vertices, fan-triangulated
  int64_t faces_read = 0;             ///< triangles after triangulation
};

struct EncodeOptions {
  int draco_quantization_bits = 0;  ///< 0 = no quantization (lossless positions), else 1..30
  int draco_compression_level = 7;  ///< 0 (fastest) .. 10 (sequential encoding)
  bool binary = true;               ///< PLY/STL binary output
};

/// Decodes a mesh from bytes. @throws InvalidInput (what and where), LimitExceeded.
TriMesh decode_mesh(std::string_view bytes, MeshFormat format, const DecodeOptions& options = {},
                    DecodeReport* report = nullptr);
/// Encodes a mesh (no deleted elements) to bytes. @throws InvalidInput on bad options.
std::string encode_mesh(const TriMesh& mesh, MeshFormat format, const EncodeOptions& options = {});

/// File wrappers: format from the extension. @throws InvalidInput (path named) on I/O errors.
TriMesh read_mesh_file(const std::string& path, const DecodeOptions& options = {},
                       DecodeReport* report = nullptr);
void write_mesh_file(const TriMesh& mesh, const std::string& path,
                     const EncodeOptions& options = {});

}  // namespace remesh::io

#pragma once
/// @file draco_mesh.h
/// Internal to core/io: TriMesh <-> draco::Mesh (positions only), shared by the Draco and the
/// glTF formats.

#include <draco/mesh/mesh.h>

#include <memory>
#include <string>
#include <string_view>

#include "core/io/mesh_io.h"

namespace remesh::io::detail {

/// Decodes a Draco triangle mesh after checking its header: point clouds and header layouts
/// the check does not cover are refused, claimed counts against options.max_faces and 1000
/// per input byte (before libdraco allocates for them). `what` prefixes every message.
/// @throws InvalidInput, LimitExceeded
std::unique_ptr<draco::Mesh> decode_draco_mesh(std::string_view bytes, const DecodeOptions& options,
                                               const std::string& what);

/// @throws InvalidInput (prefixed with `what`) unless `pos` has at least 3 components of a
///         numeric type (libdraco's bool conversion reads bytes as bool: undefined behaviour).
void check_position_attribute(const draco::PointAttribute& pos, const std::string& what);

/// Vertices are the unique POSITION values (points split only by other attributes map to one
/// vertex); checks the limits, the attribute's type and finiteness, then builds the mesh
/// (build_mesh). `what` prefixes every message ("Draco", "glTF").
/// @throws InvalidInput, TopologyError, LimitExceeded
TriMesh from_draco_mesh(const draco::Mesh& dm, const DecodeOptions& options, DecodeReport* report,
                        const char* what);

/// @throws InvalidInput naming draco_quantization_bits (0..30) or draco_compression_level
///         (0..10) when out of range.
void check_draco_options(const EncodeOptions& options);

/// Positions as float32 (identity mapping), faces in the mesh's order.
/// @throws InvalidInput on deleted elements, no faces, or a coordinate not finite in float32.
std::unique_ptr<draco::Mesh> to_draco_mesh(const TriMesh& mesh, const char* what);

/// The mesh as a Draco bitstream with the options' quantization (0 = lossless) and
/// compression level; `what` prefixes messages. @throws InvalidInput
std::string encode_draco_bytes(const TriMesh& mesh, const EncodeOptions& options, const char* what);

}  // namespace remesh::io::detail

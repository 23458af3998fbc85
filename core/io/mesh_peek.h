#pragma once
/// @file mesh_peek.h
/// What an upload declares about its size, read without decoding it: a scan that a service can
/// afford before it queues a job (no allocation, no third-party code), so that a mesh over the
/// vertex limit is refused at once instead of after waiting for a worker.

#include <cstdint>
#include <optional>
#include <string_view>

#include "core/io/mesh_io.h"

namespace remesh::io {

/// The vertex count `bytes` declare, where a scan gives it exactly as the decoder will count
/// it before any repair: OBJ (`v` statements) and PLY (`element vertex N` of the header).
/// nullopt for the other formats, or when the scan is not conclusive.
std::optional<int64_t> declared_vertices(std::string_view bytes, MeshFormat format);

/// @throws LimitExceeded (the decoder's message) when declared_vertices(bytes, format) is over
///         options.max_vertices.
void check_declared_size(std::string_view bytes, MeshFormat format, const DecodeOptions& options);

}  // namespace remesh::io

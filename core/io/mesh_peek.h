#pragma once
/// @file mesh_peek.h
/// What an upload declares about its size, read without decoding it: a scan that a service can
/// afford before it queues a job (no allocation, no third-party code), so that a mesh over the
/// vertex limit is refused at once instead of after waiting for a worker. DeclaredSizeScan
/// does the same scan on an upload that arrives in pieces, a piece at a time, so that no single
/// step costs more than the piece it is given (a service scans each message as it receives it,
/// and the end of the upload costs nothing more).

#include <cstdint>
#include <optional>
#include <string>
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

/// declared_vertices over pieces: after feed() of every piece in order, vertices() equals
/// declared_vertices() of their concatenation, wherever the pieces were cut. Each feed() costs
/// time proportional to its piece; the scan keeps at most the first 64 KiB (PLY: the header).
class DeclaredSizeScan {
 public:
  explicit DeclaredSizeScan(MeshFormat format) : format_(format) {}

  /// Scans the next piece of the upload.
  void feed(std::string_view piece);
  /// What the pieces fed so far declare (declared_vertices of their concatenation).
  std::optional<int64_t> vertices() const;
  /// @throws LimitExceeded (the decoder's message) when vertices() is over
  ///         options.max_vertices; check_declared_size of the concatenation.
  void check(const DecodeOptions& options) const;

 private:
  /// OBJ: where the scan stands in the current line.
  enum class Line : unsigned char {
    start,  ///< only blanks so far
    v,      ///< a `v` after the blanks: a vertex statement if a blank follows
    rest,   ///< decided; skip to the newline
  };
  MeshFormat format_;
  Line line_ = Line::start;
  int64_t obj_vertices_ = 0;
  std::string head_;  ///< PLY: the first 64 KiB (where the header must end)
};

}  // namespace remesh::io

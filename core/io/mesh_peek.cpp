#include "core/io/mesh_peek.h"

#include <algorithm>
#include <cstring>

#include "core/io/mesh_builder.h"

namespace remesh::io {
namespace {

bool blank(char c) { return c == ' ' || c == '\t'; }

constexpr size_t kPlyHeaderBytes = 64u << 10;  // where a PLY header must end

/// `element vertex N` in a PLY header (before `end_header`, within the first 64 KiB).
std::optional<int64_t> ply_declared_vertices(std::string_view s) {
  const std::string_view header = s.substr(0, std::min(s.size(), kPlyHeaderBytes));
  const size_t end = header.find("end_header");
  if (header.substr(0, 3) != "ply" || end == std::string_view::npos) return std::nullopt;
  const std::string_view key = "\nelement vertex ";
  const size_t at = header.substr(0, end).find(key);
  if (at == std::string_view::npos) return std::nullopt;
  int64_t n = 0;
  size_t i = at + key.size(), digits = 0;
  for (; i < end && header[i] >= '0' && header[i] <= '9' && digits < 18; ++i, ++digits)
    n = 10 * n + (header[i] - '0');
  if (digits == 0 || (i < end && header[i] != '\n' && header[i] != '\r' && !blank(header[i])))
    return std::nullopt;
  return n;
}

/// The decoder's refusal of a declared count over options.max_vertices.
void check_count(const std::optional<int64_t>& n, MeshFormat format, const DecodeOptions& options) {
  if (options.max_vertices > 0 && n)
    detail::check_limits(*n, 0, options, format == MeshFormat::obj ? "OBJ" : "PLY");
}

}  // namespace

void DeclaredSizeScan::feed(std::string_view piece) {
  if (format_ == MeshFormat::ply) {
    if (head_.size() < kPlyHeaderBytes)
      head_.append(piece.substr(0, std::min(piece.size(), kPlyHeaderBytes - head_.size())));
    return;
  }
  if (format_ != MeshFormat::obj) return;
  // OBJ: count the lines whose first token is `v` (vertex positions; `vt`/`vn` are other
  // statements). The state carries a line cut between two pieces over to the next.
  size_t at = 0;
  while (at < piece.size()) {
    switch (line_) {
      case Line::start:
        while (at < piece.size() && blank(piece[at])) ++at;
        if (at == piece.size()) return;
        if (piece[at] == 'v') {
          line_ = Line::v;
          ++at;
        } else {
          line_ = Line::rest;  // this character may be the newline: rest looks at it
        }
        break;
      case Line::v:
        if (blank(piece[at])) ++obj_vertices_;
        line_ = Line::rest;
        break;
      case Line::rest: {
        const void* nl = std::memchr(piece.data() + at, '\n', piece.size() - at);
        if (!nl) return;
        at = static_cast<size_t>(static_cast<const char*>(nl) - piece.data()) + 1;
        line_ = Line::start;
        break;
      }
    }
  }
}

std::optional<int64_t> DeclaredSizeScan::vertices() const {
  switch (format_) {
    case MeshFormat::obj: return obj_vertices_;
    case MeshFormat::ply: return ply_declared_vertices(head_);
    default: return std::nullopt;
  }
}

void DeclaredSizeScan::check(const DecodeOptions& options) const {
  check_count(vertices(), format_, options);
}

std::optional<int64_t> declared_vertices(std::string_view bytes, MeshFormat format) {
  if (format == MeshFormat::ply) return ply_declared_vertices(bytes);  // no copy of the header
  DeclaredSizeScan scan(format);
  scan.feed(bytes);
  return scan.vertices();
}

void check_declared_size(std::string_view bytes, MeshFormat format, const DecodeOptions& options) {
  if (options.max_vertices <= 0) return;
  check_count(declared_vertices(bytes, format), format, options);
}

}  // namespace remesh::io

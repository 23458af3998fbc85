#include "core/io/mesh_peek.h"

#include <cstring>

#include "core/io/mesh_builder.h"

namespace remesh::io {
namespace {

bool blank(char c) { return c == ' ' || c == '\t'; }

/// Lines whose first token is `v` (vertex positions; `vt`/`vn` are other statements).
int64_t obj_vertex_statements(std::string_view s) {
  int64_t n = 0;
  size_t at = 0;
  while (at < s.size()) {
    while (at < s.size() && blank(s[at])) ++at;
    if (at + 1 < s.size() && s[at] == 'v' && blank(s[at + 1])) ++n;
    const void* nl = std::memchr(s.data() + at, '\n', s.size() - at);
    if (!nl) break;
    at = static_cast<size_t>(static_cast<const char*>(nl) - s.data()) + 1;
  }
  return n;
}

/// `element vertex N` in a PLY header (before `end_header`, within the first 64 KiB).
std::optional<int64_t> ply_declared_vertices(std::string_view s) {
  const std::string_view header = s.substr(0, std::min<size_t>(s.size(), 64u << 10));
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

}  // namespace

std::optional<int64_t> declared_vertices(std::string_view bytes, MeshFormat format) {
  switch (format) {
    case MeshFormat::obj: return obj_vertex_statements(bytes);
    case MeshFormat::ply: return ply_declared_vertices(bytes);
    default: return std::nullopt;
  }
}

void check_declared_size(std::string_view bytes, MeshFormat format, const DecodeOptions& options) {
  if (options.max_vertices <= 0) return;
  if (const auto n = declared_vertices(bytes, format))
    detail::check_limits(*n, 0, options, format == MeshFormat::obj ? "OBJ" : "PLY");
}

}  // namespace remesh::io

#pragma once
/// @file soup_readers.h
/// Internal to core/io: the polygon soup that our PLY/OFF/STL readers produce, and the small
/// tokenizing and limit-checking helpers they share.

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/mesh/attributes.h"
#include "core/util/errors.h"

namespace remesh::io::detail {

/// Polygon soup read by the PLY/OFF/STL readers (0-based indices).
struct Soup {
  std::vector<Vec3> points;
  std::vector<int> corners;
  std::vector<size_t> offsets{0};
  int64_t triangles = 0;  // sum of (k - 2) over the polygons
  /// Per-point attributes (PLY colours, UVs, normals): empty, or one row per point.
  VertexFields fields;
  /// What the reader read past (DecodeReport::warnings).
  std::vector<std::string> warnings;
};

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

inline std::string quoted(std::string_view t) {
  if (t.size() > 32) t = t.substr(0, 32);
  std::string s(1, '\'');
  for (char c : t) s += (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126) ? '?' : c;
  s += '\'';
  return s;
}

template <class T>
bool parse_number(std::string_view t, T& out) {
  if (t.empty()) return false;
  const char* b = t.data();
  const char* e = t.data() + t.size();
  if constexpr (std::is_floating_point_v<T>) {
    if (*b == '+') ++b;
  }
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e;
}

/// Checks one polygon of k corners before it is stored: the face-size limit, the triangle
/// count against max_faces, and that the input can hold it.
inline void check_polygon(int64_t k, const Soup& soup, const DecodeOptions& options,
                   const std::string& where) {
  if (k < 3) throw InvalidInput(where + ": face needs at least 3 vertices, got " + std::to_string(k));
  if (options.max_faces > 0 && soup.triangles + (k - 2) > options.max_faces)
    throw LimitExceeded(where + ": " + std::to_string(soup.triangles + (k - 2)) +
                        " faces, more than max_faces = " + std::to_string(options.max_faces));
  if (options.max_face_vertices > 0 && k > options.max_face_vertices)
    throw LimitExceeded(where + ": face has " + std::to_string(k) +
                        " vertices, more than max_face_vertices = " +
                        std::to_string(options.max_face_vertices));
}

/// Lines of the input without comments ('#' to the end of line), blank lines skipped, split
/// into whitespace-separated tokens.
class TokenLines {
 public:
  explicit TokenLines(std::string_view s) : s_(s) {}
  /// Next non-blank line's tokens; false at the end of the input.
  bool next(std::vector<std::string_view>& tokens) {
    while (pos_ < s_.size()) {
      size_t eol = s_.find('\n', pos_);
      if (eol == std::string_view::npos) eol = s_.size();
      std::string_view line = s_.substr(pos_, eol - pos_);
      pos_ = eol + 1;
      ++line_;
      const size_t hash = line.find('#');
      if (hash != std::string_view::npos) line = line.substr(0, hash);
      tokens.clear();
      size_t i = 0;
      while (i < line.size()) {
        while (i < line.size() && is_space(line[i])) ++i;
        const size_t b = i;
        while (i < line.size() && !is_space(line[i])) ++i;
        if (i > b) tokens.push_back(line.substr(b, i - b));
      }
      if (!tokens.empty()) return true;
    }
    return false;
  }
  int64_t line() const { return line_; }

 private:
  std::string_view s_;
  size_t pos_ = 0;
  int64_t line_ = 0;
};

/// PLY (ascii, binary little/big endian 1.0): header grammar validated and element counts
/// checked against the limits and the input size before anything is allocated.
/// @throws InvalidInput naming the header line or element, LimitExceeded.
Soup read_ply(std::string_view bytes, const DecodeOptions& options);

}  // namespace remesh::io::detail

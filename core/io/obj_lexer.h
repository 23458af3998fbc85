#pragma once
/// @file obj_lexer.h
/// Internal to core/io: the OBJ reader's lexing (obj_format.cpp): statements of the buffer
/// (line continuations joined), their keywords, the spans of their tokens, and the "OBJ line
/// N: ..." error. Spaces are soup_readers.h's is_space: a statement never holds a '\n' (the
/// one character it counts that OBJ's lines do not), so it reads as OBJ's space.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>
#include <string_view>

#include "core/io/soup_readers.h"

namespace remesh::io::detail::obj {

inline const char* skip_space(const char* p, const char* end) {
  while (p < end && is_space(*p)) ++p;
  return p;
}

inline const char* token_end(const char* p, const char* end) {
  while (p < end && !is_space(*p)) ++p;
  return p;
}

/// @throws InvalidInput "OBJ line <line>: <what>".
[[noreturn]] void fail(int64_t line, const std::string& what);

/// The token at p (at most 32 characters), quoted, for messages.
std::string snippet(const char* p, const char* end);

/// Statements of the buffer, one a line: [begin, end) without the '\n' and a trailing '\r'.
/// A line that ends with a backslash (spaces or tabs may follow it; not inside a '#' comment)
/// continues on the next one, as the OBJ format allows for long statements: such a statement
/// is joined into a buffer of the cursor (valid until the next call), the backslash and the
/// line break becoming one space. line() is the number of the statement's first line.
class LineCursor {
 public:
  explicit LineCursor(std::string_view s) : p_(s.data()), end_(s.data() + s.size()) {}
  bool next(const char*& b, const char*& e) {
    if (p_ >= end_) return false;
    physical(b, e);
    first_ = line_;
    const char* cont = continuation(b, e);
    if (!cont) return true;
    joined_.assign(b, cont);
    while (cont) {
      joined_ += ' ';
      if (p_ >= end_) break;  // a backslash on the last line continues into nothing
      physical(b, e);
      cont = continuation(b, e);
      joined_.append(b, cont ? cont : e);
    }
    b = joined_.data();
    e = b + joined_.size();
    return true;
  }
  int64_t line() const { return first_; }

 private:
  // The next line as it stands in the buffer.
  void physical(const char*& b, const char*& e) {
    const void* nl = std::memchr(p_, '\n', static_cast<size_t>(end_ - p_));
    const char* eol = nl ? static_cast<const char*>(nl) : end_;
    b = p_;
    e = eol;
    if (e > b && e[-1] == '\r') --e;
    p_ = nl ? eol + 1 : end_;
    ++line_;
  }
  // The backslash that continues line [b, e) on the next one, or nullptr.
  static const char* continuation(const char* b, const char* e) {
    while (e > b && (e[-1] == ' ' || e[-1] == '\t')) --e;
    if (e == b || e[-1] != '\\') return nullptr;
    if (std::memchr(b, '#', static_cast<size_t>(e - b))) return nullptr;  // part of a comment
    return e - 1;
  }

  const char* p_;
  const char* end_;
  int64_t line_ = 0;   // lines read
  int64_t first_ = 0;  // first line of the current statement
  std::string joined_;
};

/// 'v', 'f' or 'l' when the line is a vertex, face or polyline statement, 't' for `vt`, 'n'
/// for `vn`, else 0. b is moved past the keyword.
inline char statement(const char*& b, const char* e) {
  b = skip_space(b, e);
  if (b == e) return 0;
  const char c = *b;
  if ((c == 'v' || c == 'f' || c == 'l') && (b + 1 == e || is_space(b[1]))) {
    ++b;
    return c;
  }
  if (c == 'v' && b + 1 < e && (b[1] == 't' || b[1] == 'n') && (b + 2 == e || is_space(b[2]))) {
    b += 2;
    return b[-1];
  }
  return 0;
}

/// When [b, e) (b past leading space) starts with keyword `kw` followed by space or the end:
/// the keyword's argument, the rest of the statement without surrounding space; else nullopt.
inline std::optional<std::string_view> keyword_argument(const char* b, const char* e,
                                                        std::string_view kw) {
  const size_t n = kw.size();
  if (static_cast<size_t>(e - b) < n || std::memcmp(b, kw.data(), n) != 0) return std::nullopt;
  if (b + n < e && !is_space(b[n])) return std::nullopt;
  const char* p = skip_space(b + n, e);
  while (e > p && is_space(e[-1])) --e;
  return std::string_view(p, static_cast<size_t>(e - p));
}

/// Number of triangles a face line yields (its vertex tokens - 2), for locating a triangle.
int64_t face_token_count(const char* b, const char* e);

/// Line of the OBJ face statement that produced triangle t (error path only).
int64_t locate_triangle(std::string_view bytes, size_t t);

}  // namespace remesh::io::detail::obj

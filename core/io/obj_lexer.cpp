// OBJ lexing helpers off the hot path (error messages, locating a triangle); see obj_lexer.h.
#include "core/io/obj_lexer.h"

#include <algorithm>

#include "core/util/errors.h"

namespace remesh::io::detail::obj {

void fail(int64_t line, const std::string& what) {
  throw InvalidInput("OBJ line " + std::to_string(line) + ": " + what);
}

std::string snippet(const char* p, const char* end) {
  const char* e = token_end(p, end);
  if (e - p > 32) e = p + 32;
  std::string s(1, '\'');
  s.append(p, e);
  s += '\'';
  return s;
}

int64_t face_token_count(const char* b, const char* e) {
  int64_t n = 0;
  for (b = skip_space(b, e); b < e && *b != '#'; b = skip_space(token_end(b, e), e)) ++n;
  return n;
}

int64_t locate_triangle(std::string_view bytes, size_t t) {
  LineCursor lines(bytes);
  const char *b, *e;
  int64_t seen = 0;
  while (lines.next(b, e)) {
    if (statement(b, e) != 'f') continue;
    seen += std::max<int64_t>(face_token_count(b, e) - 2, 0);
    if (static_cast<int64_t>(t) < seen) return lines.line();
  }
  return lines.line();
}

}  // namespace remesh::io::detail::obj

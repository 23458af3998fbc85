#pragma once
/// @file json.h
/// A JSON string literal of any text: quotes, backslashes and control characters escaped;
/// with html_safe also '<' (as \u003c), so the text can sit inside an HTML <script> element.

#include <cstdio>
#include <string>
#include <string_view>

namespace remesh {

inline std::string json_quote(std::string_view s, bool html_safe = false) {
  std::string r = "\"";
  for (const char c : s) {
    switch (c) {
      case '"': r += "\\\""; break;
      case '\\': r += "\\\\"; break;
      case '\n': r += "\\n"; break;
      case '\r': r += "\\r"; break;
      case '\t': r += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || (html_safe && c == '<')) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned char>(c));
          r += buf;
        } else {
          r += c;
        }
    }
  }
  return r + "\"";
}

}  // namespace remesh

#pragma once
/// @file format.h
/// Decimal text of doubles for messages and surface specs, in the library's two forms: the
/// shortest text that reads back to the same double ("0.3", "1e-09"), and the fixed
/// 17-significant-digit form of printf's "%.17g" ("0.29999999999999999"), which also reads
/// back exactly.

#include <charconv>
#include <cstdio>
#include <string>

namespace remesh {

/// The shortest decimal text that parses back to x (std::to_chars): "1", "0.3", "inf", "nan".
inline std::string shortest_decimal(double x) {
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, res.ptr);
}

/// x with 17 significant digits ("%.17g"): "1", "0.29999999999999999", "inf", "nan".
inline std::string decimal_17g(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

}  // namespace remesh

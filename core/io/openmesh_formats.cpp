// PLY, OFF, STL: our own readers (OpenMesh's readers trust header counts, hang on truncated
// PLY headers and read uninitialized OFF counts; see tests/hostile), and OpenMesh's writers
// to memory streams. OpenMesh's IO header must come before the mesh kernel (tri_mesh.h).
#include <OpenMesh/Core/IO/MeshIO.hh>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>
#include <unordered_map>

#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

/// Polygon soup read by the PLY/OFF/STL readers (0-based indices).
struct Soup {
  std::vector<Vec3> points;
  std::vector<int> corners;
  std::vector<size_t> offsets{0};
  int64_t triangles = 0;  // sum of (k - 2) over the polygons
};

std::string extension(MeshFormat format) {
  std::string s(1, '.');
  s += format_name(format);
  return s;
}

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

std::string quoted(std::string_view t) {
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
void check_polygon(int64_t k, const Soup& soup, const DecodeOptions& options,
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

// ---- OFF ------------------------------------------------------------------------------------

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

Soup read_off(std::string_view bytes, const DecodeOptions& options) {
  TokenLines lines(bytes);
  std::vector<std::string_view> t;
  auto fail = [&](const std::string& what) -> void {
    throw InvalidInput("OFF line " + std::to_string(lines.line()) + ": " + what);
  };
  if (!lines.next(t)) throw InvalidInput("OFF: no header (expected 'OFF')");
  // Keyword [ST][C][N][4][n]OFF; 4OFF / nOFF (other dimensions) and binary OFF are refused.
  {
    std::string_view k = t[0];
    if (k.size() < 3 || k.substr(k.size() - 3) != "OFF")
      fail("expected the keyword OFF (or COFF, NOFF, STOFF, ...), got " + quoted(k));
    std::string_view pre = k.substr(0, k.size() - 3);
    if (pre.substr(0, 2) == "ST") pre.remove_prefix(2);
    if (!pre.empty() && pre[0] == 'C') pre.remove_prefix(1);
    if (!pre.empty() && pre[0] == 'N') pre.remove_prefix(1);
    if (!pre.empty() && (pre[0] == '4' || pre[0] == 'n'))
      fail("only 3-dimensional OFF is supported, got " + quoted(k));
    if (!pre.empty()) fail("unknown OFF keyword " + quoted(k));
  }
  size_t first = 1;
  if (t.size() > 1 && t[1] == "BINARY") fail("binary OFF is not supported");
  if (t.size() == 1) {
    if (!lines.next(t)) fail("missing vertex/face counts after the keyword");
    first = 0;
  }
  if (t.size() - first < 2)
    fail("expected the counts 'vertices faces [edges]', got " + std::to_string(t.size() - first) +
         " number(s)");
  int64_t n[2] = {0, 0};
  for (int i = 0; i < 2; ++i)
    if (!parse_number(t[first + i], n[i]) || n[i] < 0 ||
        n[i] > std::numeric_limits<int>::max())
      fail(std::string(i == 0 ? "vertex" : "face") + " count " + quoted(t[first + i]) +
           " is not a count");
  if (t.size() - first > 2) {
    int64_t ne = 0;
    if (!parse_number(t[first + 2], ne)) fail("edge count " + quoted(t[first + 2]) + " is not a number");
  }
  const int64_t nv = n[0], nf = n[1];
  check_limits(nv, nf, options, "OFF");
  // A vertex needs at least 6 bytes ("0 0 0\n"), a face at least 8 ("3 0 1 2\n").
  if (6 * nv + 8 * nf > static_cast<int64_t>(bytes.size()) + 2)
    fail("header claims " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
         " faces, more than " + std::to_string(bytes.size()) + " bytes can hold");
  Soup soup;
  soup.points.reserve(static_cast<size_t>(nv));
  soup.offsets.reserve(static_cast<size_t>(nf) + 1);
  for (int64_t i = 0; i < nv; ++i) {
    if (!lines.next(t))
      throw InvalidInput("OFF: input ends after " + std::to_string(i) + " of " +
                         std::to_string(nv) + " vertices");
    if (t.size() < 3) fail("vertex " + std::to_string(i) + " needs 3 coordinates");
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      double x = 0;
      if (!parse_number(t[k], x)) fail("vertex " + std::to_string(i) + ": bad number " + quoted(t[k]));
      if (!std::isfinite(x)) fail("vertex " + std::to_string(i) + ": non-finite coordinate");
      p[k] = x;
    }
    soup.points.push_back(p);
  }
  std::vector<int> seen;
  for (int64_t f = 0; f < nf; ++f) {
    if (!lines.next(t))
      throw InvalidInput("OFF: input ends after " + std::to_string(f) + " of " +
                         std::to_string(nf) + " faces");
    const std::string where = "OFF line " + std::to_string(lines.line()) + ": face " + std::to_string(f);
    int64_t k = 0;
    if (!parse_number(t[0], k)) throw InvalidInput(where + ": bad corner count " + quoted(t[0]));
    check_polygon(k, soup, options, where);
    if (static_cast<int64_t>(t.size()) - 1 < k)
      throw InvalidInput(where + ": " + std::to_string(k) + " corners declared, " +
                         std::to_string(t.size() - 1) + " given");
    for (int64_t j = 1; j <= k; ++j) {
      int64_t idx = 0;
      if (!parse_number(t[static_cast<size_t>(j)], idx) || idx < 0 || idx >= nv)
        throw InvalidInput(where + ": vertex index " + quoted(t[static_cast<size_t>(j)]) +
                           " out of range (" + std::to_string(nv) + " vertices)");
      soup.corners.push_back(static_cast<int>(idx));
    }
    soup.offsets.push_back(soup.corners.size());
    soup.triangles += k - 2;
  }
  return soup;
}

// ---- STL ------------------------------------------------------------------------------------

bool starts_with_solid(std::string_view bytes) {
  size_t i = 0;
  while (i < bytes.size() && is_space(bytes[i])) ++i;
  return bytes.substr(i, 5) == "solid";
}

/// Binary STL: 80-byte header, uint32 n, n records of 50 bytes (normal, 3 corners, attribute).
Soup read_stl_binary(std::string_view bytes, const DecodeOptions& options) {
  if (bytes.size() < 84) throw InvalidInput("binary STL: input of " + std::to_string(bytes.size()) +
                                            " bytes is shorter than the 84-byte header");
  uint32_t n = 0;
  std::memcpy(&n, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  const uint64_t room = (bytes.size() - 84) / 50;
  if (84 + 50 * static_cast<uint64_t>(n) != bytes.size())
    throw InvalidInput("binary STL: header claims " + std::to_string(n) +
                       " triangles but the file has room for " + std::to_string(room));
  check_limits(0, n, options, "STL");
  Soup soup;
  soup.points.resize(3 * static_cast<size_t>(n));
  for (uint32_t t = 0; t < n; ++t) {
    const char* rec = bytes.data() + 84 + 50 * static_cast<size_t>(t) + 12;
    for (int c = 0; c < 3; ++c) {
      Vec3& p = soup.points[3 * static_cast<size_t>(t) + c];
      for (int k = 0; k < 3; ++k) {
        uint32_t u = 0;
        std::memcpy(&u, rec + 12 * c + 4 * k, 4);
        if constexpr (std::endian::native == std::endian::big) u = __builtin_bswap32(u);
        const float x = std::bit_cast<float>(u);
        if (!std::isfinite(x))
          throw InvalidInput("STL triangle " + std::to_string(t) + ": non-finite coordinate");
        p[k] = x;
      }
    }
  }
  return soup;
}

/// ASCII STL: solid / facet normal / outer loop / vertex x y z (3x) / endloop / endfacet /
/// endsolid. Coordinates are read as float32 (as binary STL stores them).
Soup read_stl_ascii(std::string_view bytes, const DecodeOptions& options) {
  TokenLines lines(bytes);
  std::vector<std::string_view> t;
  auto fail = [&](const std::string& what) -> void {
    throw InvalidInput("STL line " + std::to_string(lines.line()) + ": " + what);
  };
  Soup soup;
  int in_facet = -1;  // vertices of the open facet, -1 outside a facet
  int64_t facets = 0;
  bool ended = false;
  while (lines.next(t)) {
    const std::string_view k = t[0];
    if (ended) {
      if (k == "solid") { ended = false; continue; }  // several solids in one file
      fail("text after endsolid: " + quoted(k));
    }
    if (k == "solid" || k == "outer" || k == "endloop") continue;
    if (k == "endsolid") { ended = true; continue; }
    if (k == "facet") {
      if (in_facet >= 0) fail("facet inside a facet");
      in_facet = 0;
      ++facets;
      check_limits(0, facets, options, "STL");
      continue;
    }
    if (k == "endfacet") {
      if (in_facet != 3) fail("facet has " + std::to_string(std::max(in_facet, 0)) + " vertices, need 3");
      in_facet = -1;
      continue;
    }
    if (k == "vertex") {
      if (in_facet < 0) fail("vertex outside a facet");
      if (in_facet == 3) fail("facet has more than 3 vertices");
      if (t.size() != 4) fail("vertex needs 3 coordinates");
      Vec3 p;
      for (int j = 0; j < 3; ++j) {
        float x = 0;
        if (!parse_number(t[static_cast<size_t>(j) + 1], x))
          fail("bad number " + quoted(t[static_cast<size_t>(j) + 1]));
        if (!std::isfinite(x)) fail("non-finite coordinate");
        p[j] = x;
      }
      soup.points.push_back(p);
      ++in_facet;
      continue;
    }
    fail("unknown keyword " + quoted(k));
  }
  if (in_facet >= 0) throw InvalidInput("STL: input ends inside a facet");
  return soup;
}

/// Welds exact duplicate positions (STL has no shared vertices) and makes the corners;
/// triangles that weld to fewer than 3 distinct vertices are dropped.
void weld_stl(Soup& soup, const DecodeOptions& options, DecodeReport* report) {
  struct Hash {
    size_t operator()(const Vec3& p) const {
      size_t h = 0;
      for (int k = 0; k < 3; ++k) h = h * 1000003u ^ std::hash<double>()(p[k] + 0.0);
      return h;
    }
  };
  const size_t n_raw = soup.points.size();
  std::unordered_map<Vec3, int, Hash> first;
  first.reserve(n_raw);
  std::vector<Vec3> welded;
  std::vector<int> remap(n_raw);
  for (size_t i = 0; i < n_raw; ++i) {
    const Vec3 p = soup.points[i] + Vec3::Zero();  // -0 == 0
    auto [it, inserted] = first.emplace(p, static_cast<int>(welded.size()));
    if (inserted) welded.push_back(soup.points[i]);
    remap[i] = it->second;
  }
  if (report) report->vertices_welded = static_cast<int64_t>(n_raw - welded.size());
  check_limits(static_cast<int64_t>(welded.size()), 0, options, "STL");
  soup.points = std::move(welded);
  soup.corners.clear();
  soup.offsets.assign(1, 0);
  for (size_t t = 0; t + 2 < n_raw; t += 3) {
    const int a = remap[t], b = remap[t + 1], c = remap[t + 2];
    if (a == b || b == c || a == c) continue;
    soup.corners.insert(soup.corners.end(), {a, b, c});
    soup.offsets.push_back(soup.corners.size());
    ++soup.triangles;
  }
}

// ---- PLY ------------------------------------------------------------------------------------

enum class PlyType : uint8_t { i8, u8, i16, u16, i32, u32, f32, f64 };

bool ply_type(std::string_view s, PlyType& t) {
  static const std::pair<std::string_view, PlyType> names[] = {
      {"char", PlyType::i8},     {"int8", PlyType::i8},     {"uchar", PlyType::u8},
      {"uint8", PlyType::u8},    {"short", PlyType::i16},   {"int16", PlyType::i16},
      {"ushort", PlyType::u16},  {"uint16", PlyType::u16},  {"int", PlyType::i32},
      {"int32", PlyType::i32},   {"uint", PlyType::u32},    {"uint32", PlyType::u32},
      {"float", PlyType::f32},   {"float32", PlyType::f32}, {"double", PlyType::f64},
      {"float64", PlyType::f64}};
  for (const auto& [n, v] : names)
    if (s == n) {
      t = v;
      return true;
    }
  return false;
}

size_t ply_size(PlyType t) {
  switch (t) {
    case PlyType::i8: case PlyType::u8: return 1;
    case PlyType::i16: case PlyType::u16: return 2;
    case PlyType::i32: case PlyType::u32: case PlyType::f32: return 4;
    case PlyType::f64: return 8;
  }
  return 1;
}

bool ply_integral(PlyType t) { return t != PlyType::f32 && t != PlyType::f64; }

struct PlyProperty {
  std::string name;
  bool list = false;
  PlyType count_type = PlyType::u8;
  PlyType type = PlyType::f32;
};
struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyFormat { ascii, binary_le, binary_be };

/// Reads PLY values (ascii tokens or binary scalars) from the data section.
class PlyData {
 public:
  PlyData(std::string_view data, PlyFormat format) : s_(data), format_(format) {}
  size_t remaining() const { return s_.size() - pos_; }

  /// Reads one value of type t; false at the end of the data or on a malformed value.
  bool read(PlyType t, double& out) {
    if (format_ == PlyFormat::ascii) {
      while (pos_ < s_.size() && is_space(s_[pos_])) ++pos_;
      const size_t b = pos_;
      while (pos_ < s_.size() && !is_space(s_[pos_])) ++pos_;
      const std::string_view tok = s_.substr(b, pos_ - b);
      if (tok.empty()) return false;
      if (ply_integral(t)) {
        int64_t v = 0;
        if (!parse_number(tok, v)) return false;
        out = static_cast<double>(v);
      } else if (t == PlyType::f32) {
        float v = 0;
        if (!parse_number(tok, v)) return false;
        out = v;
      } else {
        if (!parse_number(tok, out)) return false;
      }
      return true;
    }
    const size_t n = ply_size(t);
    if (remaining() < n) return false;
    unsigned char b[8];
    std::memcpy(b, s_.data() + pos_, n);
    pos_ += n;
    const bool swap = (format_ == PlyFormat::binary_le) != (std::endian::native == std::endian::little);
    if (swap) std::reverse(b, b + n);
    switch (t) {
      case PlyType::i8: out = static_cast<int8_t>(b[0]); break;
      case PlyType::u8: out = b[0]; break;
      case PlyType::i16: { int16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::u16: { uint16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::i32: { int32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::u32: { uint32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::f32: { float v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::f64: { double v; std::memcpy(&v, b, 8); out = v; break; }
    }
    return true;
  }
  /// Smallest number of bytes a value of type t takes (ascii: 1 character, binary: its size).
  size_t min_bytes(PlyType t) const { return format_ == PlyFormat::ascii ? 1 : ply_size(t); }

 private:
  std::string_view s_;
  size_t pos_ = 0;
  PlyFormat format_;
};

Soup read_ply(std::string_view bytes, const DecodeOptions& options) {
  constexpr size_t kMaxHeader = 64 * 1024;
  // ---- header: validated line by line before anything is allocated for its counts.
  std::vector<PlyElement> elements;
  PlyFormat format = PlyFormat::ascii;
  bool have_format = false;
  size_t pos = 0;
  int64_t line = 0;
  bool ended = false;
  while (!ended) {
    const size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos || eol >= kMaxHeader)
      throw InvalidInput(eol == std::string_view::npos && bytes.size() < kMaxHeader
                             ? "PLY header line " + std::to_string(line + 1) +
                                   ": input ends before end_header"
                             : "PLY header: no end_header within the first 64 KiB");
    std::string_view l = bytes.substr(pos, eol - pos);
    pos = eol + 1;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    auto fail = [&](const std::string& what) -> void {
      throw InvalidInput("PLY header line " + std::to_string(line) + ": " + what);
    };
    std::vector<std::string_view> t;
    for (size_t i = 0; i < l.size();) {
      while (i < l.size() && (l[i] == ' ' || l[i] == '\t')) ++i;
      const size_t b = i;
      while (i < l.size() && l[i] != ' ' && l[i] != '\t') ++i;
      if (i > b) t.push_back(l.substr(b, i - b));
    }
    if (line == 1) {
      if (t.size() != 1 || t[0] != "ply") fail("expected 'ply'");
      continue;
    }
    if (t.empty()) fail("empty line");
    for (std::string_view tok : t)
      for (char c : tok)
        if (static_cast<unsigned char>(c) < 33 || static_cast<unsigned char>(c) > 126)
          if (t[0] != "comment" && t[0] != "obj_info") fail("non-printable character");
    const std::string_view k = t[0];
    if (k == "comment" || k == "obj_info") continue;
    if (k == "format") {
      if (have_format) fail("second format line");
      if (!elements.empty()) fail("format after an element");
      if (t.size() != 3 || t[2] != "1.0") fail("expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
      if (t[1] == "ascii") format = PlyFormat::ascii;
      else if (t[1] == "binary_little_endian") format = PlyFormat::binary_le;
      else if (t[1] == "binary_big_endian") format = PlyFormat::binary_be;
      else fail("unknown format " + quoted(t[1]));
      have_format = true;
    } else if (k == "element") {
      if (!have_format) fail("element before the format line");
      if (t.size() != 3) fail("expected 'element NAME COUNT'");
      int64_t n = 0;
      if (!parse_number(t[2], n) || n < 0 || n > std::numeric_limits<int>::max())
        fail("element count " + quoted(t[2]) + " is not a count");
      elements.push_back({std::string(t[1]), n, {}});
    } else if (k == "property") {
      if (elements.empty()) fail("property before any element");
      PlyProperty p;
      if (t.size() >= 2 && t[1] == "list") {
        if (t.size() != 5) fail("expected 'property list COUNT_TYPE TYPE NAME'");
        p.list = true;
        if (!ply_type(t[2], p.count_type) || !ply_integral(p.count_type))
          fail("bad list count type " + quoted(t[2]));
        if (!ply_type(t[3], p.type)) fail("unknown type " + quoted(t[3]));
        p.name = std::string(t[4]);
      } else {
        if (t.size() != 3) fail("expected 'property TYPE NAME'");
        if (!ply_type(t[1], p.type)) fail("unknown type " + quoted(t[1]));
        p.name = std::string(t[2]);
      }
      elements.back().properties.push_back(std::move(p));
    } else if (k == "end_header") {
      if (t.size() != 1) fail("text after end_header");
      ended = true;
    } else {
      fail("unknown keyword " + quoted(k));
    }
  }
  if (!have_format) throw InvalidInput("PLY header: no format line");
  PlyData data(bytes.substr(pos), format);

  // ---- the elements we use, the limits and the size bound.
  int vertex_el = -1, face_el = -1;
  int px = -1, py = -1, pz = -1, pidx = -1;
  uint64_t min_total = 0;
  for (size_t e = 0; e < elements.size(); ++e) {
    const PlyElement& el = elements[e];
    if (el.count > 0 && el.properties.empty())
      throw InvalidInput("PLY header: element '" + el.name + "' has no properties");
    uint64_t min_each = 0;
    for (const auto& p : el.properties) min_each += data.min_bytes(p.list ? p.count_type : p.type);
    min_total += min_each * static_cast<uint64_t>(el.count);
    if (el.name == "vertex" && vertex_el < 0) {
      vertex_el = static_cast<int>(e);
      for (size_t i = 0; i < el.properties.size(); ++i) {
        const auto& p = el.properties[i];
        if (p.list) continue;
        if (p.name == "x") px = static_cast<int>(i);
        if (p.name == "y") py = static_cast<int>(i);
        if (p.name == "z") pz = static_cast<int>(i);
      }
      if (px < 0 || py < 0 || pz < 0)
        throw InvalidInput("PLY header: vertex element has no x, y and z properties");
    } else if (el.name == "face" && face_el < 0) {
      face_el = static_cast<int>(e);
      for (size_t i = 0; i < el.properties.size(); ++i) {
        const auto& p = el.properties[i];
        if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) pidx = static_cast<int>(i);
      }
      if (pidx < 0)
        throw InvalidInput("PLY header: face element has no vertex_indices list property");
      if (!ply_integral(elements[e].properties[static_cast<size_t>(pidx)].type))
        throw InvalidInput("PLY header: vertex_indices are not integers");
    }
  }
  if (vertex_el < 0) throw InvalidInput("PLY header: no vertex element");
  const int64_t nv = elements[static_cast<size_t>(vertex_el)].count;
  const int64_t nf = face_el < 0 ? 0 : elements[static_cast<size_t>(face_el)].count;
  check_limits(nv, nf, options, "PLY");
  // ASCII: a value needs at least 1 character plus a separator.
  const uint64_t room = format == PlyFormat::ascii ? data.remaining() / 2 + 1 : data.remaining();
  if (min_total > room)
    throw InvalidInput("PLY header: the element counts need at least " + std::to_string(min_total) +
                       " bytes of data, the input has " + std::to_string(data.remaining()));

  // ---- data.
  Soup soup;
  soup.points.reserve(static_cast<size_t>(nv));
  soup.offsets.reserve(static_cast<size_t>(nf) + 1);
  for (size_t e = 0; e < elements.size(); ++e) {
    const PlyElement& el = elements[e];
    const bool is_v = static_cast<int>(e) == vertex_el, is_f = static_cast<int>(e) == face_el;
    for (int64_t i = 0; i < el.count; ++i) {
      const std::string where = "PLY " + el.name + " " + std::to_string(i);
      Vec3 p(0, 0, 0);
      for (size_t j = 0; j < el.properties.size(); ++j) {
        const PlyProperty& prop = el.properties[j];
        double v = 0;
        if (!prop.list) {
          if (!data.read(prop.type, v))
            throw InvalidInput(where + ": truncated or malformed value of '" + prop.name + "'");
          if (is_v) {
            if (static_cast<int>(j) == px) p[0] = v;
            if (static_cast<int>(j) == py) p[1] = v;
            if (static_cast<int>(j) == pz) p[2] = v;
          }
          continue;
        }
        double count = 0;
        if (!data.read(prop.count_type, count) || count < 0)
          throw InvalidInput(where + ": truncated or malformed count of '" + prop.name + "'");
        const auto k = static_cast<int64_t>(count);
        const bool indices = is_f && static_cast<int>(j) == pidx;
        if (indices) check_polygon(k, soup, options, where);
        if (static_cast<uint64_t>(k) * data.min_bytes(prop.type) > data.remaining())
          throw InvalidInput(where + ": list '" + prop.name + "' of " + std::to_string(k) +
                             " values runs past the end of the input");
        for (int64_t c = 0; c < k; ++c) {
          if (!data.read(prop.type, v))
            throw InvalidInput(where + ": truncated or malformed value of '" + prop.name + "'");
          if (!indices) continue;
          if (v < 0 || v >= static_cast<double>(nv))
            throw InvalidInput(where + ": vertex index " + std::to_string(static_cast<int64_t>(v)) +
                               " out of range (" + std::to_string(nv) + " vertices)");
          soup.corners.push_back(static_cast<int>(v));
        }
        if (indices) {
          soup.offsets.push_back(soup.corners.size());
          soup.triangles += k - 2;
        }
      }
      if (is_v) {
        if (!p.allFinite()) throw InvalidInput("PLY vertex " + std::to_string(i) + ": non-finite coordinate");
        soup.points.push_back(p);
      }
    }
  }
  return soup;
}

Soup read_soup(std::string_view bytes, MeshFormat format, const DecodeOptions& options,
               DecodeReport* report) {
  switch (format) {
    case MeshFormat::ply: return read_ply(bytes, options);
    case MeshFormat::off: return read_off(bytes, options);
    default: break;
  }
  Soup soup = starts_with_solid(bytes) && !(bytes.size() >= 84 && [&] {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    return 84 + 50 * static_cast<uint64_t>(n) == bytes.size();
  }()) ? read_stl_ascii(bytes, options) : read_stl_binary(bytes, options);
  weld_stl(soup, options, report);
  return soup;
}

}  // namespace

TriMesh decode_openmesh(std::string_view bytes, MeshFormat format, const DecodeOptions& options,
                        DecodeReport* report) {
  std::string name(format_name(format));
  for (char& c : name) c = static_cast<char>(c - 'a' + 'A');
  if (bytes.empty()) throw InvalidInput(name + ": empty input");
  Soup soup = read_soup(bytes, format, options, report);
  const std::vector<Vec3>& points = soup.points;
  check_limits(static_cast<int64_t>(points.size()), soup.triangles, options, name);

  Triangles triangles;
  triangles.reserve(static_cast<size_t>(soup.triangles));
  std::vector<size_t> source_face;  // polygon of each triangle, for messages
  source_face.reserve(static_cast<size_t>(soup.triangles));
  const size_t n_poly = soup.offsets.size() - 1;
  int64_t polygons = 0;
  Polygons polygon_table;
  for (size_t f = 0; f < n_poly; ++f) {
    const size_t b = soup.offsets[f], e = soup.offsets[f + 1];
    const int* c = soup.corners.data() + b;
    if (e - b > 3) {
      ++polygons;
      polygon_table.add(c, e - b, triangles.size());
    }
    for (size_t j = 1; j + 1 < e - b; ++j) {
      triangles.push_back({c[0], c[j], c[j + 1]});
      source_face.push_back(f);
    }
  }
  if (triangles.empty())
    throw InvalidInput(name + ": no faces (" + std::to_string(points.size()) +
                       " vertices read; malformed input?)");
  const auto where = [&](size_t t) { return name + " face " + std::to_string(source_face[t]); };
  TriMesh mesh = build_mesh(points, triangles, where, 0, report, &polygon_table);
  if (report) report->polygons_triangulated = polygons;
  return mesh;
}

std::string encode_openmesh(const TriMesh& mesh, MeshFormat format,
                            const EncodeOptions& options) {
  silence_openmesh();
  require_no_deleted(mesh);
  OpenMesh::IO::Options opt;
  if (options.binary && (format == MeshFormat::ply || format == MeshFormat::stl))
    opt += OpenMesh::IO::Options::Binary;
  std::ostringstream out;
  if (!OpenMesh::IO::write_mesh(mesh, out, extension(format), opt, 17))
    throw InvalidInput(std::string(format_name(format)) + " encode: OpenMesh's writer failed");
  return std::move(out).str();
}

}  // namespace remesh::io::detail

// PLY reader (ascii and binary 1.0) into a polygon soup; see soup_readers.h.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/io/mesh_builder.h"
#include "core/io/soup_readers.h"

namespace remesh::io::detail {
namespace {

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

/// Vertex properties read as attributes, by slot: colour, texture coordinate, normal.
enum Slot { kRed, kGreen, kBlue, kAlpha, kU, kV, kNx, kNy, kNz, kSlots };

/// The attribute slot of a vertex property name, -1 for none. Colours: red green blue alpha
/// (also diffuse_red ... diffuse_alpha); UVs: u v, s t, texture_u texture_v, texture_s
/// texture_t; normals: nx ny nz.
int attribute_slot(std::string_view name) {
  static const std::pair<std::string_view, Slot> names[] = {
      {"red", kRed},         {"green", kGreen},         {"blue", kBlue},
      {"alpha", kAlpha},     {"diffuse_red", kRed},     {"diffuse_green", kGreen},
      {"diffuse_blue", kBlue}, {"diffuse_alpha", kAlpha}, {"u", kU},
      {"v", kV},             {"s", kU},                 {"t", kV},
      {"texture_u", kU},     {"texture_v", kV},         {"texture_s", kU},
      {"texture_t", kV},     {"nx", kNx},               {"ny", kNy},
      {"nz", kNz}};
  for (const auto& [n, slot] : names)
    if (name == n) return slot;
  return -1;
}

}  // namespace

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
  int attr[kSlots];  // vertex property of each attribute slot, -1: none
  std::fill(attr, attr + kSlots, -1);
  bool face_texcoords = false;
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
        const int slot = attribute_slot(p.name);
        if (p.list && slot >= 0)
          throw InvalidInput("PLY header: vertex property '" + p.name + "' is a list");
        if (p.list) continue;
        if (p.name == "x") px = static_cast<int>(i);
        if (p.name == "y") py = static_cast<int>(i);
        if (p.name == "z") pz = static_cast<int>(i);
        if (slot >= 0 && attr[slot] < 0) attr[slot] = static_cast<int>(i);
      }
      if (px < 0 || py < 0 || pz < 0)
        throw InvalidInput("PLY header: vertex element has no x, y and z properties");
    } else if (el.name == "face" && face_el < 0) {
      face_el = static_cast<int>(e);
      for (size_t i = 0; i < el.properties.size(); ++i) {
        const auto& p = el.properties[i];
        if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index")) pidx = static_cast<int>(i);
        if (p.list && (p.name == "texcoord" || p.name == "texcoords")) face_texcoords = true;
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

  // ---- the attributes: colour (red green blue, alpha optional), uv, normal, each kept when
  // all its channels are there.
  Soup soup;
  const auto all = [&](int b, int n) {
    for (int k = b; k < b + n; ++k)
      if (attr[k] < 0) return false;
    return true;
  };
  const auto any = [&](int b, int n) {
    for (int k = b; k < b + n; ++k)
      if (attr[k] >= 0) return true;
    return false;
  };
  VertexFields& fields = soup.fields;
  fields.color = all(kRed, 3);
  fields.uv = all(kU, 2);
  fields.normal = all(kNx, 3);
  const auto partial = [&](bool kept, int b, int n, const char* what) {
    if (!kept && any(b, n))
      soup.warnings.push_back(std::string("PLY: the vertex element has only some of the ") + what +
                              " properties; they are not kept");
  };
  partial(fields.color, kRed, 3, "colour (red green blue)");
  partial(fields.uv, kU, 2, "texture coordinate (u v)");
  partial(fields.normal, kNx, 3, "normal (nx ny nz)");
  if (face_texcoords)
    soup.warnings.push_back("PLY: per-corner texture coordinates (face texcoord lists) are not kept");
  // Column of each vertex property in a fields row (-1: not used), and the scale of integer
  // colour channels (c / 255 for 8 bits, c / 65535 for 16, c / (2^32 - 1) for 32).
  std::vector<int> column;
  std::vector<float> color_scale;
  if (vertex_el >= 0) {
    const auto& props = elements[static_cast<size_t>(vertex_el)].properties;
    column.assign(props.size(), -1);
    color_scale.assign(props.size(), 0.0f);
    const auto set = [&](int slot, int col) {
      if (attr[slot] >= 0) column[static_cast<size_t>(attr[slot])] = col;
    };
    if (fields.color) {
      for (int k = 0; k < 4; ++k) set(kRed + k, fields.color_column() + k);
      for (int k = 0; k < 4; ++k) {
        if (attr[kRed + k] < 0) continue;
        const PlyType t = props[static_cast<size_t>(attr[kRed + k])].type;
        const size_t bytes = ply_size(t);
        color_scale[static_cast<size_t>(attr[kRed + k])] =
            !ply_integral(t) ? 0.0f : bytes == 1 ? 255.0f : bytes == 2 ? 65535.0f : 4294967295.0f;
      }
    }
    if (fields.uv)
      for (int k = 0; k < 2; ++k) set(kU + k, fields.uv_column() + k);
    if (fields.normal)
      for (int k = 0; k < 3; ++k) set(kNx + k, fields.normal_column() + k);
  }
  const size_t channels = static_cast<size_t>(fields.channels());
  fields.values.reserve(static_cast<size_t>(nv) * channels);
  std::vector<double> row(channels, 0.0);

  // ---- data.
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
            const int col = column[j];
            if (col >= 0) {
              // Colours are floats (Vec4f); an integer channel is c / (its type's maximum).
              const float scale = color_scale[j];
              if (fields.color && col < 4 && std::isfinite(v))
                v = std::abs(v) > std::numeric_limits<float>::max() ? HUGE_VAL
                    : scale > 0 ? static_cast<float>(v) / scale : static_cast<float>(v);
              if (!std::isfinite(v))
                throw InvalidInput(where + ": non-finite value of '" + prop.name + "'");
              row[static_cast<size_t>(col)] = v;
            }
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
        if (fields.color && attr[kAlpha] < 0) row[static_cast<size_t>(fields.color_column()) + 3] = 1.0;
        fields.values.insert(fields.values.end(), row.begin(), row.end());
      }
    }
  }
  return soup;
}

}  // namespace remesh::io::detail

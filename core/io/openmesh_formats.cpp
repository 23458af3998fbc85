// PLY (ply_format.cpp), OFF, STL: our own readers (OpenMesh's readers trust header counts, hang on truncated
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
#include "core/io/soup_readers.h"
#include "core/mesh/position_key.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

std::string extension(MeshFormat format) {
  std::string s(1, '.');
  s += format_name(format);
  return s;
}

// ---- OFF ------------------------------------------------------------------------------------

Soup read_off(std::string_view bytes, const DecodeOptions& options) {
  TokenLines lines(bytes);
  std::vector<std::string_view> t;
  auto fail = [&](const std::string& what) -> void {
    throw InvalidInput("OFF line " + std::to_string(lines.line()) + ": " + what);
  };
  if (!lines.next(t)) throw InvalidInput("OFF: no header (expected 'OFF')");
  // Keyword [ST][C][N][4][n]OFF; 4OFF / nOFF (other dimensions) and binary OFF are refused.
  // The counts may follow on the keyword's line, also run together with it ("OFF8 6 12",
  // as some tools write it).
  size_t first = 1;
  {
    const std::string_view k = t[0];
    const size_t at = k.find("OFF");
    if (at == std::string_view::npos)
      fail("expected the keyword OFF (or COFF, NOFF, STOFF, ...), got " + quoted(k));
    std::string_view pre = k.substr(0, at);
    const std::string_view rest = k.substr(at + 3);
    if (pre.substr(0, 2) == "ST") pre.remove_prefix(2);
    if (!pre.empty() && pre[0] == 'C') pre.remove_prefix(1);
    if (!pre.empty() && pre[0] == 'N') pre.remove_prefix(1);
    if (!pre.empty() && (pre[0] == '4' || pre[0] == 'n'))
      fail("only 3-dimensional OFF is supported, got " + quoted(k));
    if (!pre.empty() || (!rest.empty() && (rest[0] < '0' || rest[0] > '9')))
      fail("unknown OFF keyword " + quoted(k));
    if (!rest.empty()) {  // the vertex count, run together with the keyword
      t[0] = rest;
      first = 0;
    }
  }
  if (t.size() > 1 && t[1] == "BINARY") fail("binary OFF is not supported");
  if (t.size() == 1 && first == 1) {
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
  const size_t n_raw = soup.points.size();
  std::unordered_map<PositionKey, int, PositionKeyHash> first;
  first.reserve(n_raw);
  std::vector<Vec3> welded;
  std::vector<int> remap(n_raw);
  for (size_t i = 0; i < n_raw; ++i) {
    const auto [it, inserted] =
        first.emplace(PositionKey(soup.points[i]), static_cast<int>(welded.size()));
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

// ---- PLY with attributes ------------------------------------------------------------------

/// Appends value x as PLY type T: binary little endian, or ascii in the shortest form that
/// reads back as the same value.
template <class T>
void put(std::string& out, T x, bool binary) {
  if (binary) {
    char b[sizeof(T)];
    std::memcpy(b, &x, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    out.append(b, sizeof(T));
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  out.append(buf, r.ptr);
  out += ' ';
}

/// An unsigned char value (a colour channel, a face's corner count).
void put(std::string& out, unsigned x, bool binary, bool /*uchar*/) {
  if (binary) {
    out += static_cast<char>(static_cast<unsigned char>(x));
    return;
  }
  out += std::to_string(x);
  out += ' ';
}

/// PLY of a mesh with attributes, written here: OpenMesh's writer stores texture coordinates
/// as float32 and normals as float32 unless told otherwise, which does not read back exactly.
/// Positions float32 (as OpenMesh writes them), colours uchar when they came from 8-bit
/// channels (colors_are_8bit) else float, alpha when some alpha is not 1, `u v` and
/// `nx ny nz` as double.
std::string write_ply_with_fields(const TriMesh& mesh, bool binary) {
  const VertexFields f = vertex_fields(mesh);
  const bool bytes8 = colors_are_8bit(f);
  bool alpha = false;
  for (size_t v = 0; f.color && v < f.size() && !alpha; ++v) alpha = f.row(v)[3] != 1.0;
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian" : "ascii";
  out += " 1.0\nelement vertex " + std::to_string(mesh.n_vertices()) +
         "\nproperty float x\nproperty float y\nproperty float z\n";
  const char* ctype = bytes8 ? "uchar" : "float";
  if (f.color) {
    for (const char* c : {"red", "green", "blue"}) out += std::string("property ") + ctype + ' ' + c + '\n';
    if (alpha) out += std::string("property ") + ctype + " alpha\n";
  }
  if (f.uv) out += "property double u\nproperty double v\n";
  if (f.normal) out += "property double nx\nproperty double ny\nproperty double nz\n";
  out += "element face " + std::to_string(mesh.n_faces()) +
         "\nproperty list uchar int vertex_indices\nend_header\n";
  const auto eol = [&] {
    if (!binary) out.back() = '\n';
  };
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) put(out, static_cast<float>(p[k]), binary);
    const double* r = f.empty() ? nullptr : f.row(static_cast<size_t>(v.idx()));
    if (f.color)
      for (int k = 0; k < (alpha ? 4 : 3); ++k) {
        const float c = static_cast<float>(r[k]);
        if (bytes8)
          put(out, static_cast<unsigned>(std::lround(c * 255.0f)), binary, true);
        else
          put(out, c, binary);
      }
    if (f.uv)
      for (int k = 0; k < 2; ++k) put(out, r[f.uv_column() + k], binary);
    if (f.normal)
      for (int k = 0; k < 3; ++k) put(out, r[f.normal_column() + k], binary);
    eol();
  }
  for (auto fh : mesh.faces()) {
    put(out, static_cast<unsigned>(3), binary, true);
    for (auto v : mesh.fv_range(fh)) put(out, static_cast<int32_t>(v.idx()), binary);
    eol();
  }
  return out;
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
  TriMesh mesh = build_mesh(points, triangles, where, 0, report, &polygon_table, options.repair);
  attach_fields(mesh, soup.fields, points);
  if (report) {
    report->polygons_triangulated = polygons;
    report->warnings.insert(report->warnings.end(), soup.warnings.begin(), soup.warnings.end());
  }
  return mesh;
}

std::string encode_openmesh(const TriMesh& mesh, MeshFormat format,
                            const EncodeOptions& options) {
  silence_openmesh();
  require_no_deleted(mesh);
  if (format == MeshFormat::ply && has_vertex_fields(mesh))
    return write_ply_with_fields(mesh, options.binary);
  OpenMesh::IO::Options opt;
  if (options.binary && (format == MeshFormat::ply || format == MeshFormat::stl))
    opt += OpenMesh::IO::Options::Binary;
  std::ostringstream out;
  if (!OpenMesh::IO::write_mesh(mesh, out, extension(format), opt, 17))
    throw InvalidInput(std::string(format_name(format)) + " encode: OpenMesh's writer failed");
  return std::move(out).str();
}

}  // namespace remesh::io::detail

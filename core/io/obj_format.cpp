// OBJ reader and writer: the whole buffer is parsed in place (std::from_chars, no streams),
// and written into one preallocated buffer (std::to_chars, shortest round-trip form).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

inline const char* skip_space(const char* p, const char* end) {
  while (p < end && is_space(*p)) ++p;
  return p;
}

inline const char* token_end(const char* p, const char* end) {
  while (p < end && !is_space(*p)) ++p;
  return p;
}

[[noreturn]] void fail(int64_t line, const std::string& what) {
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

/// 'v', 'f' or 'l' when the line is a vertex, face or polyline statement, else 0. b is moved
/// past the keyword.
inline char statement(const char*& b, const char* e) {
  b = skip_space(b, e);
  if (b == e) return 0;
  const char c = *b;
  if ((c == 'v' || c == 'f' || c == 'l') && (b + 1 == e || is_space(b[1]))) {
    ++b;
    return c;
  }
  return 0;
}

/// Number of triangles a face line yields (its vertex tokens - 2), for locating a triangle.
int64_t face_token_count(const char* b, const char* e) {
  int64_t n = 0;
  for (b = skip_space(b, e); b < e && *b != '#'; b = skip_space(token_end(b, e), e)) ++n;
  return n;
}

/// Line of the OBJ face statement that produced triangle t (error path only).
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

class ObjParser {
 public:
  ObjParser(std::string_view bytes, const DecodeOptions& options)
      : bytes_(bytes), options_(options) {}

  void run() {
    count_statements();
    points_.reserve(static_cast<size_t>(n_v_));
    triangles_.reserve(static_cast<size_t>(n_f_));
    LineCursor lines(bytes_);
    const char *b, *e;
    while (lines.next(b, e)) {
      const char s = statement(b, e);
      if (s == 'v')
        parse_vertex(b, e, lines.line());
      else if (s == 'f')
        parse_face(b, e, lines.line());
      else if (s == 'l')
        parse_polyline(b, e, lines.line());
    }
  }

  std::vector<Vec3> points_;
  Triangles triangles_;
  int64_t polygons_ = 0;
  Polygons polygon_table_;
  int64_t max_index_ = -1;  // largest 0-based index used, and its line
  int64_t max_index_line_ = 0;
  /// Polyline segments (0-based vertex indices) and the line of each.
  std::vector<std::pair<int, int>> segments_;
  std::vector<int64_t> segment_lines_;

 private:
  // Counts v/f statements first so the limits hold before anything large is allocated.
  void count_statements() {
    LineCursor lines(bytes_);
    const char *b, *e;
    while (lines.next(b, e)) {
      const char s = statement(b, e);
      n_v_ += (s == 'v');
      n_f_ += (s == 'f');
    }
    check_limits(n_v_, n_f_, options_, "OBJ");
  }

  void parse_vertex(const char* p, const char* e, int64_t line) {
    Vec3 v;
    for (int k = 0; k < 3; ++k) {
      p = skip_space(p, e);
      if (p == e || *p == '#') fail(line, "vertex needs 3 coordinates, got " + std::to_string(k));
      const char* q = (*p == '+') ? p + 1 : p;
      double x = 0;
      const auto r = std::from_chars(q, e, x);
      if (r.ec == std::errc::result_out_of_range) fail(line, "coordinate out of range " + snippet(p, e));
      if (r.ec != std::errc() || (r.ptr < e && !is_space(*r.ptr)))
        fail(line, "bad number " + snippet(p, e));
      if (!std::isfinite(x)) fail(line, "non-finite coordinate " + snippet(p, e));
      v[k] = x;
      p = r.ptr;
    }
    points_.push_back(v);
  }

  void parse_face(const char* p, const char* e, int64_t line) {
    poly_.clear();
    const int64_t n_now = static_cast<int64_t>(points_.size());
    for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
      long long idx = 0;
      const auto r = std::from_chars(p, e, idx);
      if (r.ec != std::errc()) fail(line, "bad vertex index " + snippet(p, e));
      const char* q = r.ptr;
      if (q < e && *q == '/') {  // v/vt, v//vn, v/vt/vn: only the position index is used
        while (q < e && !is_space(*q) && ((*q >= '0' && *q <= '9') || *q == '/' || *q == '-'))
          ++q;
      }
      if (q < e && !is_space(*q)) fail(line, "bad vertex index " + snippet(p, e));
      int64_t i = 0;
      if (idx == 0) fail(line, "vertex index 0 (OBJ indices start at 1)");
      if (idx > 0) {
        i = idx - 1;
        if (i > max_index_) {
          max_index_ = i;
          max_index_line_ = line;
        }
      } else {
        i = n_now + idx;
        if (i < 0)
          fail(line, "relative vertex index " + std::to_string(idx) + " out of range (" +
                         std::to_string(n_now) + " vertices so far)");
      }
      if (i > std::numeric_limits<int>::max() - 1)
        fail(line, "vertex index " + std::to_string(idx) + " out of range");
      poly_.push_back(static_cast<int>(i));
      p = q;
      // The limit holds as the corners are read (a k-gon gives k - 2 triangles).
      if (options_.max_faces > 0 &&
          static_cast<int64_t>(triangles_.size() + poly_.size()) - 2 > options_.max_faces)
        check_limits(0, static_cast<int64_t>(triangles_.size() + poly_.size()) - 2, options_,
                     "OBJ line " + std::to_string(line));
    }
    const size_t k = poly_.size();
    if (k < 3) fail(line, "face needs at least 3 vertices, got " + std::to_string(k));
    if (options_.max_face_vertices > 0 && static_cast<int64_t>(k) > options_.max_face_vertices)
      throw LimitExceeded("OBJ line " + std::to_string(line) + ": face has " + std::to_string(k) +
                          " vertices (limit max_face_vertices = " +
                          std::to_string(options_.max_face_vertices) + ")");
    // Repeated corners: O(k) for triangles, O(k log k) (sorted copy) for polygons.
    int repeated = -1;
    if (k == 3) {
      if (poly_[0] == poly_[1] || poly_[0] == poly_[2]) repeated = poly_[0];
      else if (poly_[1] == poly_[2]) repeated = poly_[1];
    } else {
      sorted_.assign(poly_.begin(), poly_.end());
      std::sort(sorted_.begin(), sorted_.end());
      const auto it = std::adjacent_find(sorted_.begin(), sorted_.end());
      if (it != sorted_.end()) repeated = *it;
    }
    if (repeated >= 0)
      fail(line, "degenerate face, vertex " + std::to_string(int64_t{repeated} + 1) + " repeated");
    if (k > 3) {
      ++polygons_;
      polygon_table_.add(poly_.data(), k, triangles_.size());
    }
    for (size_t j = 1; j + 1 < k; ++j) triangles_.push_back({poly_[0], poly_[j], poly_[j + 1]});
  }

  // `l v1 v2 ...` (v or v/vt tokens): consecutive pairs become explicit feature edges.
  void parse_polyline(const char* p, const char* e, int64_t line) {
    const int64_t n_now = static_cast<int64_t>(points_.size());
    int prev = -1;
    for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
      long long idx = 0;
      const auto r = std::from_chars(p, e, idx);
      if (r.ec != std::errc() || idx == 0) fail(line, "bad polyline vertex index " + snippet(p, e));
      const char* q = r.ptr;
      while (q < e && !is_space(*q) && ((*q >= '0' && *q <= '9') || *q == '/' || *q == '-')) ++q;
      if (q < e && !is_space(*q)) fail(line, "bad polyline vertex index " + snippet(p, e));
      const long long i = idx > 0 ? idx - 1 : n_now + idx;
      if (i < 0 || i > std::numeric_limits<int>::max() - 1)
        fail(line, "polyline vertex index " + std::to_string(idx) + " out of range");
      if (prev >= 0 && prev != static_cast<int>(i)) {
        segments_.emplace_back(prev, static_cast<int>(i));
        segment_lines_.push_back(line);
      }
      prev = static_cast<int>(i);
      p = q;
    }
  }

  std::string_view bytes_;
  const DecodeOptions& options_;
  int64_t n_v_ = 0;
  int64_t n_f_ = 0;
  std::vector<int> poly_;
  std::vector<int> sorted_;
};

}  // namespace

TriMesh decode_obj(std::string_view bytes, const DecodeOptions& options, DecodeReport* report) {
  if (bytes.empty()) throw InvalidInput("OBJ: empty input");
  ObjParser parser(bytes, options);
  parser.run();
  const int64_t nv = static_cast<int64_t>(parser.points_.size());
  if (parser.triangles_.empty())
    throw InvalidInput("OBJ: no faces (" + std::to_string(nv) + " vertices read)");
  if (parser.max_index_ >= nv)
    fail(parser.max_index_line_, "vertex index " + std::to_string(parser.max_index_ + 1) +
                                     " out of range (" + std::to_string(nv) + " vertices)");
  const auto where = [bytes](size_t t) {
    return "OBJ line " + std::to_string(locate_triangle(bytes, t)) + ": triangle " +
           std::to_string(t);
  };
  for (size_t k = 0; k < parser.segments_.size(); ++k) {
    const auto [a, b] = parser.segments_[k];
    if (std::max(a, b) >= nv)
      fail(parser.segment_lines_[k], "polyline vertex index " + std::to_string(std::max(a, b) + 1) +
                                         " out of range (" + std::to_string(nv) + " vertices)");
  }
  TriMesh mesh = build_mesh(parser.points_, parser.triangles_, where, 1, report,
                            &parser.polygon_table_, options.repair);
  if (report) {
    report->polygons_triangulated = parser.polygons_;
    report->feature_edges = std::move(parser.segments_);
  }
  return mesh;
}

std::string encode_obj(const TriMesh& mesh) {
  require_no_deleted(mesh);
  constexpr size_t kNumber = 25;  // longest shortest-form double is 24 characters
  std::string out;
  out.resize(mesh.n_vertices() * (3 * kNumber + 3) + mesh.n_faces() * (3 * 12 + 3) + 16);
  char* p = out.data();
  char* const end = out.data() + out.size();
  for (auto v : mesh.vertices()) {
    const Vec3& x = mesh.point(v);
    *p++ = 'v';
    for (int k = 0; k < 3; ++k) {
      *p++ = ' ';
      p = std::to_chars(p, end, x[k]).ptr;
    }
    *p++ = '\n';
  }
  for (auto f : mesh.faces()) {
    *p++ = 'f';
    for (auto v : mesh.fv_range(f)) {
      *p++ = ' ';
      p = std::to_chars(p, end, v.idx() + 1).ptr;
    }
    *p++ = '\n';
  }
  out.resize(static_cast<size_t>(p - out.data()));
  // Interior feature edges (core/features) as two-point polylines, read back as features.
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e) || !mesh.status(e).feature()) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    out += "l " + std::to_string(mesh.from_vertex_handle(h).idx() + 1) + ' ' +
           std::to_string(mesh.to_vertex_handle(h).idx() + 1) + '\n';
  }
  return out;
}

}  // namespace remesh::io::detail

// OBJ reader: the whole buffer is parsed in place (std::from_chars, no streams). The writer is
// obj_writer.cpp.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <unordered_map>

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
std::optional<std::string_view> keyword_argument(const char* b, const char* e, std::string_view kw) {
  const size_t n = kw.size();
  if (static_cast<size_t>(e - b) < n || std::memcmp(b, kw.data(), n) != 0) return std::nullopt;
  if (b + n < e && !is_space(b[n])) return std::nullopt;
  const char* p = skip_space(b + n, e);
  while (e > p && is_space(e[-1])) --e;
  return std::string_view(p, static_cast<size_t>(e - p));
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
      else if (s == 't')
        parse_texcoord(b, e, lines.line());
      else if (s == 'n')
        parse_normal(b, e, lines.line());
      else if (const auto name = keyword_argument(b, e, "usemtl"))
        use_material(*name);
      else if (const auto file = keyword_argument(b, e, "mtllib"))
        mtllib_ = std::string(*file), has_mtllib_ = true;
    }
  }

  /// The material library of the file (usemtl names in order of first use, mtllib), or
  /// nullptr when it has neither statement.
  std::shared_ptr<const MaterialLibrary> library() const {
    if (names_.empty() && !has_mtllib_ && !has_usemtl_) return nullptr;
    auto lib = std::make_shared<MaterialLibrary>();
    lib->names = names_;
    lib->obj_mtllib = mtllib_;
    return lib;
  }

  /// The corner UVs of every triangle (3 a triangle) when the file's UVs have seams (then
  /// fields() has no UVs), else empty.
  std::vector<Eigen::Vector2d> triangle_corner_uvs() const {
    std::vector<Eigen::Vector2d> uv;
    if (!corner_uvs_) return uv;
    uv.reserve(3 * tri_vt_.size());
    for (const auto& t : tri_vt_)
      for (int vt : t) uv.push_back(texcoords_[static_cast<size_t>(vt)]);
    return uv;
  }

  /// The per-vertex attributes of the file (one row per `v`), after the index checks (which
  /// fail naming the line): colours when every vertex has one, UVs / normals when every face
  /// corner has one and no vertex has two different ones; what is dropped adds a warning.
  VertexFields fields(std::vector<std::string>& warnings) {
    const int64_t nv = static_cast<int64_t>(points_.size());
    if (max_vt_ >= static_cast<int64_t>(texcoords_.size()))
      fail(max_vt_line_, "texture coordinate index " + std::to_string(max_vt_ + 1) +
                             " out of range (" + std::to_string(texcoords_.size()) +
                             " texture coordinates)");
    if (max_vn_ >= static_cast<int64_t>(normals_.size()))
      fail(max_vn_line_, "normal index " + std::to_string(max_vn_ + 1) + " out of range (" +
                             std::to_string(normals_.size()) + " normals)");
    VertexFields f;
    f.color = n_colored_ == nv && nv > 0;
    if (n_colored_ > 0 && !f.color)
      warnings.push_back("OBJ: " + std::to_string(nv - n_colored_) + " of " + std::to_string(nv) +
                         " vertices have no colour; vertex colours are not kept");
    // Per vertex: the first corner's vt / vn index, then whether another corner differs.
    const auto per_vertex = [&](bool texcoord, std::vector<int>& of) {
      const char* name = texcoord ? "texture coordinates" : "normals";
      int64_t with = 0;
      for (const Corner& c : corners_) with += (texcoord ? c.vt : c.vn) >= 0;
      if (with == 0) return false;
      if (with < static_cast<int64_t>(corners_.size())) {
        warnings.push_back("OBJ: " + std::to_string(corners_.size() - static_cast<size_t>(with)) +
                           " of " + std::to_string(corners_.size()) + " face corners have no " +
                           (texcoord ? "texture coordinate" : "normal") + "; " + name +
                           " are not kept");
        return false;
      }
      of.assign(static_cast<size_t>(nv), -1);
      std::vector<char> seam(static_cast<size_t>(nv), 0);
      int64_t seams = 0;
      for (const Corner& c : corners_) {
        const int a = texcoord ? c.vt : c.vn;
        int& first = of[static_cast<size_t>(c.v)];
        if (first < 0) first = a;
        if (first == a || seam[static_cast<size_t>(c.v)]) continue;
        const bool same = texcoord ? texcoords_[static_cast<size_t>(a)] == texcoords_[static_cast<size_t>(first)]
                                   : normals_[static_cast<size_t>(a)] == normals_[static_cast<size_t>(first)];
        if (same) continue;
        seam[static_cast<size_t>(c.v)] = 1;
        ++seams;
      }
      if (seams > 0 && texcoord) {  // UV seams: the UVs are read per corner
        corner_uvs_ = true;
        return false;
      }
      if (seams > 0) {
        warnings.push_back("OBJ: " + std::to_string(seams) + " vertices have several " + name +
                           (texcoord ? " (UV seams)" : " (normal creases)") + "; " + name +
                           " are not kept");
        return false;
      }
      return true;
    };
    std::vector<int> vt_of, vn_of;
    f.uv = per_vertex(true, vt_of);
    f.normal = per_vertex(false, vn_of);
    if (f.empty()) return f;
    f.values.resize(static_cast<size_t>(nv) * static_cast<size_t>(f.channels()));
    for (size_t i = 0; i < static_cast<size_t>(nv); ++i) {
      double* r = f.row(i);
      if (f.color)
        for (int c = 0; c < 4; ++c) *r++ = colors_[4 * i + static_cast<size_t>(c)];
      if (f.uv) {  // a vertex no face uses: (0, 0)
        const Eigen::Vector2d t = vt_of[i] >= 0 ? texcoords_[static_cast<size_t>(vt_of[i])] : Eigen::Vector2d(0, 0);
        *r++ = t[0];
        *r++ = t[1];
      }
      if (f.normal) {  // a vertex no face uses: (0, 0, 0)
        const Vec3 n = vn_of[i] >= 0 ? normals_[static_cast<size_t>(vn_of[i])] : Vec3(0, 0, 0);
        for (int c = 0; c < 3; ++c) *r++ = n[c];
      }
    }
    return f;
  }

  /// One corner of a face: its vertex, texture coordinate and normal (0-based; -1: none).
  struct Corner {
    int v, vt, vn;
  };

  std::vector<Vec3> points_;
  Triangles triangles_;
  int64_t polygons_ = 0;
  Polygons polygon_table_;
  int64_t max_index_ = -1;  // largest 0-based index used, and its line
  int64_t max_index_line_ = 0;
  /// Polyline segments (0-based vertex indices) and the line of each.
  std::vector<std::pair<int, int>> segments_;
  std::vector<int64_t> segment_lines_;
  /// The vt of each triangle's corners (when the file has vt statements), and the group of
  /// each triangle (when it has usemtl statements: index into names_, -1 before the first).
  std::vector<std::array<int, 3>> tri_vt_;
  std::vector<int> tri_group_;
  /// `v x y z r g b [a]` colours (RGBA, 4 a vertex, allocated at the first one; colored_[i]:
  /// whether vertex i has one).
  std::vector<float> colors_;
  std::vector<char> colored_;
  int64_t n_colored_ = 0;
  std::vector<Eigen::Vector2d> texcoords_;  // vt
  std::vector<Vec3> normals_;               // vn
  /// Face corners with their vt / vn indices, kept when the file has vt or vn statements.
  std::vector<Corner> corners_;
  int64_t max_vt_ = -1, max_vt_line_ = 0;  // largest 0-based vt / vn index used, and its line
  int64_t max_vn_ = -1, max_vn_line_ = 0;

 private:
  // Counts v/f statements first so the limits hold before anything large is allocated.
  void count_statements() {
    LineCursor lines(bytes_);
    const char *b, *e;
    while (lines.next(b, e)) {
      const char s = statement(b, e);
      n_v_ += (s == 'v');
      n_f_ += (s == 'f');
      n_vt_ += (s == 't');
      n_vn_ += (s == 'n');
      if (s == 0 && keyword_argument(b, e, "usemtl")) has_usemtl_ = true;
    }
    check_limits(n_v_, n_f_, options_, "OBJ");
    texcoords_.reserve(static_cast<size_t>(n_vt_));
    normals_.reserve(static_cast<size_t>(n_vn_));
  }

  /// Reads up to `max` numbers of type T from [p, e) into out; @return how many (stops at the
  /// first token that is not one, or a comment). A non-finite value fails naming `what`.
  template <class T>
  int read_numbers(const char*& p, const char* e, int max, T* out, int64_t line, const char* what) {
    int n = 0;
    for (; n < max; ++n) {
      p = skip_space(p, e);
      if (p == e || *p == '#') break;
      const char* q = (*p == '+') ? p + 1 : p;
      T x = 0;
      const auto r = std::from_chars(q, e, x);
      if (r.ec == std::errc::result_out_of_range) fail(line, std::string(what) + " out of range " + snippet(p, e));
      if (r.ec != std::errc() || (r.ptr < e && !is_space(*r.ptr))) break;
      if (!std::isfinite(x)) fail(line, std::string("non-finite ") + what + " " + snippet(p, e));
      out[n] = x;
      p = r.ptr;
    }
    return n;
  }

  // `vt u [v [w]]`: u and v kept (v = 0 when absent).
  void parse_texcoord(const char* p, const char* e, int64_t line) {
    double t[3] = {0, 0, 0};
    if (read_numbers(p, e, 3, t, line, "texture coordinate") < 1)
      fail(line, "texture coordinate needs a number, got " + snippet(skip_space(p, e), e));
    texcoords_.emplace_back(t[0], t[1]);
  }

  // `vn x y z`.
  void parse_normal(const char* p, const char* e, int64_t line) {
    double n[3] = {0, 0, 0};
    const int k = read_numbers(p, e, 3, n, line, "normal");
    if (k < 3) fail(line, "normal needs 3 coordinates, got " + std::to_string(k));
    normals_.emplace_back(n[0], n[1], n[2]);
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
    // `v x y z r g b [a]`: a colour when 3 or 4 numbers follow (a single one is the weight w).
    float c[5] = {0, 0, 0, 1, 0};
    const int k = read_numbers(p, e, 5, c, line, "colour");
    p = skip_space(p, e);
    const bool colored = (k == 3 || k == 4) && (p == e || *p == '#');
    if (k == 3) c[3] = 1;
    if (colored && colors_.empty()) {
      colors_.resize(4 * static_cast<size_t>(n_v_));
      colored_.resize(static_cast<size_t>(n_v_));
    }
    if (colored) {
      const size_t i = points_.size() - 1;
      std::copy(c, c + 4, colors_.begin() + static_cast<std::ptrdiff_t>(4 * i));
      colored_[i] = 1;
      ++n_colored_;
    }
  }

  /// The vt (texcoord) or vn index at q (moved past it), 0-based. Zero and relative indices
  /// before the first element fail naming the line; the upper bound is checked at the end.
  int attribute_index(const char*& q, const char* e, const char* token, int64_t line, bool texcoord) {
    const char* what = texcoord ? "texture coordinate index " : "normal index ";
    long long idx = 0;
    const auto r = std::from_chars(q, e, idx);
    if (r.ec != std::errc()) fail(line, std::string("bad ") + what + snippet(token, e));
    q = r.ptr;
    if (idx == 0) fail(line, std::string(what) + "0 (OBJ indices start at 1)");
    const int64_t n_now = static_cast<int64_t>(texcoord ? texcoords_.size() : normals_.size());
    const int64_t i = idx > 0 ? idx - 1 : n_now + idx;
    if (i < 0)
      fail(line, std::string("relative ") + what + std::to_string(idx) + " out of range (" +
                     std::to_string(n_now) + (texcoord ? " texture coordinates" : " normals") +
                     " so far)");
    if (i > std::numeric_limits<int>::max() - 1)
      fail(line, std::string(what) + std::to_string(idx) + " out of range");
    int64_t& max = texcoord ? max_vt_ : max_vn_;
    if (i > max) {
      max = i;
      (texcoord ? max_vt_line_ : max_vn_line_) = line;
    }
    return static_cast<int>(i);
  }

  /// A face with more than max_face_vertices corners, `p` at the first one over: refused,
  /// with the corners counted (not read) to the end of the statement.
  [[noreturn]] void refuse_long_face(const char* p, const char* e, int64_t line) const {
    int64_t k = options_.max_face_vertices;
    for (; p < e && *p != '#'; p = skip_space(p, e)) {
      ++k;
      p = token_end(p, e);
    }
    throw LimitExceeded("OBJ line " + std::to_string(line) + ": face has " + std::to_string(k) +
                        " vertices (limit max_face_vertices = " +
                        std::to_string(options_.max_face_vertices) + ")");
  }

  void parse_face(const char* p, const char* e, int64_t line) {
    poly_.clear();
    poly_vt_.clear();
    poly_vn_.clear();
    const int64_t n_now = static_cast<int64_t>(points_.size());
    for (p = skip_space(p, e); p < e && *p != '#'; p = skip_space(p, e)) {
      if (options_.max_face_vertices > 0 &&
          static_cast<int64_t>(poly_.size()) == options_.max_face_vertices)
        refuse_long_face(p, e, line);
      long long idx = 0;
      const auto r = std::from_chars(p, e, idx);
      if (r.ec != std::errc()) fail(line, "bad vertex index " + snippet(p, e));
      const char* q = r.ptr;
      int vt = -1, vn = -1;
      if (q < e && *q == '/') {  // v/vt, v//vn, v/vt/vn
        ++q;
        if (q < e && *q != '/' && !is_space(*q)) vt = attribute_index(q, e, p, line, true);
        if (q < e && *q == '/') {
          ++q;
          if (q < e && !is_space(*q)) vn = attribute_index(q, e, p, line, false);
        }
      }
      if (q < e && !is_space(*q)) fail(line, "bad vertex index " + snippet(p, e));
      poly_vt_.push_back(vt);
      poly_vn_.push_back(vn);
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
    for (size_t j = 1; j + 1 < k; ++j) {
      triangles_.push_back({poly_[0], poly_[j], poly_[j + 1]});
      if (n_vt_ > 0) tri_vt_.push_back({poly_vt_[0], poly_vt_[j], poly_vt_[j + 1]});
      if (has_usemtl_) tri_group_.push_back(group_);
    }
    if (n_vt_ > 0 || n_vn_ > 0)
      for (size_t j = 0; j < k; ++j) corners_.push_back({poly_[j], poly_vt_[j], poly_vn_[j]});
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

  // `usemtl NAME`: the faces that follow are in group NAME (numbered in order of first use).
  // A bare `usemtl` (as encode_obj writes before faces of no group) ends the group.
  void use_material(std::string_view name) {
    if (name.empty()) {
      group_ = -1;
      return;
    }
    const auto [it, added] = group_of_.try_emplace(std::string(name), static_cast<int>(names_.size()));
    if (added) names_.push_back(it->first);
    group_ = it->second;
  }

  std::string_view bytes_;
  const DecodeOptions& options_;
  bool corner_uvs_ = false;
  bool has_usemtl_ = false;  // counted before the faces are read
  bool has_mtllib_ = false;
  std::string mtllib_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, int> group_of_;
  int group_ = -1;
  int64_t n_v_ = 0;
  int64_t n_f_ = 0;
  int64_t n_vt_ = 0;
  int64_t n_vn_ = 0;
  std::vector<int> poly_;
  std::vector<int> poly_vt_;
  std::vector<int> poly_vn_;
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
  std::vector<std::string> warnings;
  const VertexFields fields = parser.fields(warnings);
  TriMesh mesh = build_mesh(parser.points_, parser.triangles_, where, 1, report,
                            &parser.polygon_table_, options.repair);
  attach_fields(mesh, fields, parser.points_);
  attach_face_data(mesh, parser.points_, parser.triangles_, parser.triangle_corner_uvs(),
                   parser.tri_group_);
  set_material_library(mesh, parser.library());
  if (report) {
    report->warnings.insert(report->warnings.end(), warnings.begin(), warnings.end());
    report->polygons_triangulated = parser.polygons_;
    report->feature_edges = std::move(parser.segments_);
  }
  return mesh;
}

}  // namespace remesh::io::detail

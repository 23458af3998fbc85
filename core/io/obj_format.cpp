// OBJ reader: the whole buffer is parsed in place (std::from_chars, no streams). This file
// holds the statement parser and decode_obj; the lexing is obj_lexer.h, the per-corner vt / vn
// / colour data and its resolution per vertex obj_attributes.h. The writer is obj_writer.cpp.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/io/mesh_builder.h"
#include "core/io/obj_attributes.h"
#include "core/io/obj_lexer.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace obj {
namespace {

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

  std::vector<Vec3> points_;
  Triangles triangles_;
  int64_t polygons_ = 0;
  Polygons polygon_table_;
  int64_t max_index_ = -1;  // largest 0-based index used, and its line
  int64_t max_index_line_ = 0;
  /// Polyline segments (0-based vertex indices) and the line of each.
  std::vector<std::pair<int, int>> segments_;
  std::vector<int64_t> segment_lines_;
  /// The group of each triangle (when the file has usemtl statements: index into names_, -1
  /// before the first).
  std::vector<int> tri_group_;
  /// vt / vn / colours, fed as the statements are read.
  ObjCornerData attributes_;

 private:
  // Counts v/f statements first so the limits hold before anything large is allocated.
  void count_statements() {
    LineCursor lines(bytes_);
    const char *b, *e;
    int64_t n_vt = 0, n_vn = 0;
    while (lines.next(b, e)) {
      const char s = statement(b, e);
      n_v_ += (s == 'v');
      n_f_ += (s == 'f');
      n_vt += (s == 't');
      n_vn += (s == 'n');
      if (s == 0 && keyword_argument(b, e, "usemtl")) has_usemtl_ = true;
    }
    check_limits(n_v_, n_f_, options_, "OBJ");
    attributes_.expect(n_v_, n_vt, n_vn);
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
    attributes_.add_texcoord(t[0], t[1]);
  }

  // `vn x y z`.
  void parse_normal(const char* p, const char* e, int64_t line) {
    double n[3] = {0, 0, 0};
    const int k = read_numbers(p, e, 3, n, line, "normal");
    if (k < 3) fail(line, "normal needs 3 coordinates, got " + std::to_string(k));
    attributes_.add_normal(n[0], n[1], n[2]);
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
    if (colored) attributes_.set_color(points_.size() - 1, c);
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
        if (q < e && *q != '/' && !is_space(*q)) vt = attributes_.index(q, e, p, line, true);
        if (q < e && *q == '/') {
          ++q;
          if (q < e && !is_space(*q)) vn = attributes_.index(q, e, p, line, false);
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
      if (has_usemtl_) tri_group_.push_back(group_);
    }
    attributes_.add_face(poly_, poly_vt_, poly_vn_);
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
  bool has_usemtl_ = false;  // counted before the faces are read
  bool has_mtllib_ = false;
  std::string mtllib_;
  std::vector<std::string> names_;
  std::unordered_map<std::string, int> group_of_;
  int group_ = -1;
  int64_t n_v_ = 0;
  int64_t n_f_ = 0;
  std::vector<int> poly_;
  std::vector<int> poly_vt_;
  std::vector<int> poly_vn_;
  std::vector<int> sorted_;
};

}  // namespace
}  // namespace obj

TriMesh decode_obj(std::string_view bytes, const DecodeOptions& options, DecodeReport* report) {
  if (bytes.empty()) throw InvalidInput("OBJ: empty input");
  obj::ObjParser parser(bytes, options);
  parser.run();
  const int64_t nv = static_cast<int64_t>(parser.points_.size());
  if (parser.triangles_.empty())
    throw InvalidInput("OBJ: no faces (" + std::to_string(nv) + " vertices read)");
  if (parser.max_index_ >= nv)
    obj::fail(parser.max_index_line_, "vertex index " + std::to_string(parser.max_index_ + 1) +
                                          " out of range (" + std::to_string(nv) + " vertices)");
  const auto where = [bytes](size_t t) {
    return "OBJ line " + std::to_string(obj::locate_triangle(bytes, t)) + ": triangle " +
           std::to_string(t);
  };
  for (size_t k = 0; k < parser.segments_.size(); ++k) {
    const auto [a, b] = parser.segments_[k];
    if (std::max(a, b) >= nv)
      obj::fail(parser.segment_lines_[k],
                "polyline vertex index " + std::to_string(std::max(a, b) + 1) + " out of range (" +
                    std::to_string(nv) + " vertices)");
  }
  std::vector<std::string> warnings;
  const VertexFields fields = parser.attributes_.fields(nv, warnings);
  TriMesh mesh = build_mesh(parser.points_, parser.triangles_, where, 1, report,
                            &parser.polygon_table_, options.repair);
  attach_fields(mesh, fields, parser.points_);
  attach_face_data(mesh, parser.points_, parser.triangles_,
                   parser.attributes_.triangle_corner_uvs(), parser.tri_group_);
  set_material_library(mesh, parser.library());
  if (report) {
    report->warnings.insert(report->warnings.end(), warnings.begin(), warnings.end());
    report->polygons_triangulated = parser.polygons_;
    report->feature_edges = std::move(parser.segments_);
  }
  return mesh;
}

}  // namespace remesh::io::detail

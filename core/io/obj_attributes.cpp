// OBJ per-corner attributes (vt / vn / colours) and their resolution per vertex; see
// obj_attributes.h.
#include "core/io/obj_attributes.h"

#include <algorithm>
#include <charconv>
#include <limits>

#include "core/io/obj_lexer.h"

namespace remesh::io::detail::obj {

void ObjCornerData::expect(int64_t n_v, int64_t n_vt, int64_t n_vn) {
  n_v_ = n_v;
  n_vt_ = n_vt;
  n_vn_ = n_vn;
  texcoords_.reserve(static_cast<size_t>(n_vt_));
  normals_.reserve(static_cast<size_t>(n_vn_));
}

void ObjCornerData::set_color(size_t i, const float* rgba) {
  if (colors_.empty()) {
    colors_.resize(4 * static_cast<size_t>(n_v_));
    colored_.resize(static_cast<size_t>(n_v_));
  }
  std::copy(rgba, rgba + 4, colors_.begin() + static_cast<std::ptrdiff_t>(4 * i));
  colored_[i] = 1;
  ++n_colored_;
}

int ObjCornerData::index(const char*& q, const char* e, const char* token, int64_t line,
                         bool texcoord) {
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

void ObjCornerData::add_face(const std::vector<int>& v, const std::vector<int>& vt,
                             const std::vector<int>& vn) {
  const size_t k = v.size();
  if (n_vt_ > 0)
    for (size_t j = 1; j + 1 < k; ++j) tri_vt_.push_back({vt[0], vt[j], vt[j + 1]});
  if (n_vt_ > 0 || n_vn_ > 0)
    for (size_t j = 0; j < k; ++j) corners_.push_back({v[j], vt[j], vn[j]});
}

std::vector<Eigen::Vector2d> ObjCornerData::triangle_corner_uvs() const {
  std::vector<Eigen::Vector2d> uv;
  if (!corner_uvs_) return uv;
  uv.reserve(3 * tri_vt_.size());
  for (const auto& t : tri_vt_)
    for (int vt : t) uv.push_back(texcoords_[static_cast<size_t>(vt)]);
  return uv;
}

VertexFields ObjCornerData::fields(int64_t nv, std::vector<std::string>& warnings) {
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

}  // namespace remesh::io::detail::obj

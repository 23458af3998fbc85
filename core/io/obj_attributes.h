#pragma once
/// @file obj_attributes.h
/// Internal to core/io: the OBJ reader's per-corner attributes (obj_format.cpp feeds them as
/// it parses): `vt` texture coordinates, `vn` normals, `v x y z r g b [a]` colours and the
/// vt / vn index of every face corner, resolved at the end into per-vertex fields, or into
/// per-corner UVs when the UVs have seams.

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh/attributes.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::io::detail::obj {

class ObjCornerData {
 public:
  /// For a file of n_v `v`, n_vt `vt` and n_vn `vn` statements (counted before the parse, the
  /// limits checked): reserves the vt / vn storage.
  void expect(int64_t n_v, int64_t n_vt, int64_t n_vn);

  void add_texcoord(double u, double v) { texcoords_.emplace_back(u, v); }
  void add_normal(double x, double y, double z) { normals_.emplace_back(x, y, z); }
  /// The colour (RGBA) of vertex i (0-based, < n_v).
  void set_color(size_t i, const float* rgba);

  /// The vt (texcoord) or vn index at q (moved past it), 0-based; `token` is the face
  /// corner's token, for messages. Zero and relative indices before the first element fail
  /// naming the line; the upper bound is checked by fields().
  int index(const char*& q, const char* e, const char* token, int64_t line, bool texcoord);

  /// A face's corners: vertex, vt and vn index of each (0-based; -1: none), fan-triangulated
  /// from the first corner as the triangles are.
  void add_face(const std::vector<int>& v, const std::vector<int>& vt, const std::vector<int>& vn);

  /// The per-vertex attributes of the file (one row per `v`, nv of them), after the index
  /// checks (which fail naming the line): colours when every vertex has one, UVs / normals
  /// when every face corner has one and no vertex has two different ones; what is dropped
  /// adds a warning.
  VertexFields fields(int64_t nv, std::vector<std::string>& warnings);

  /// The corner UVs of every triangle (3 a triangle) when the file's UVs have seams (then
  /// fields() has no UVs; call it first), else empty.
  std::vector<Eigen::Vector2d> triangle_corner_uvs() const;

 private:
  /// One corner of a face: its vertex, texture coordinate and normal (0-based; -1: none).
  struct Corner {
    int v, vt, vn;
  };

  int64_t n_v_ = 0;
  int64_t n_vt_ = 0;
  int64_t n_vn_ = 0;
  bool corner_uvs_ = false;
  /// The vt of each triangle's corners (when the file has vt statements).
  std::vector<std::array<int, 3>> tri_vt_;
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
};

}  // namespace remesh::io::detail::obj

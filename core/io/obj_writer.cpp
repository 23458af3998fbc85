// OBJ writer: one preallocated buffer (std::to_chars, shortest round-trip form). The reader is
// obj_format.cpp.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <string>

#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {

std::string encode_obj(const TriMesh& mesh) {
  require_no_deleted(mesh);
  constexpr size_t kNumber = 25;  // longest shortest-form double is 24 characters
  constexpr size_t kFloat = 16;   // and float, 15
  const bool corner = has_corner_uvs(mesh);
  const bool color = mesh.has_vertex_colors(), uv = !corner && mesh.has_vertex_texcoords2D(),
             normal = mesh.has_vertex_normals();
  // Corner UVs: one `vt` per distinct value (by bits), vt_of[3 f + i] for corner i of face f.
  std::vector<Eigen::Vector2d> vts;
  std::vector<int> vt_of;
  if (corner) {
    const auto uvs = corner_uvs(mesh);
    std::unordered_map<std::string, int> index;
    vt_of.reserve(3 * uvs.size());
    for (const auto& face : uvs)
      for (const Eigen::Vector2d& t : face) {
        std::string key(sizeof(double) * 2, '\0');
        std::memcpy(key.data(), t.data(), key.size());
        const auto [it, added] = index.try_emplace(std::move(key), static_cast<int>(vts.size()));
        if (added) vts.push_back(t);
        vt_of.push_back(it->second);
      }
  }
  // Face groups: `usemtl NAME` before each run of faces of one group (a bare `usemtl` before
  // faces of none after a group), the library's `mtllib` first.
  const std::vector<int> groups = face_groups(mesh);
  const auto library = material_library(mesh);
  const auto group_name = [&](int g) {
    if (library && g < static_cast<int>(library->names.size()) && !library->names[static_cast<size_t>(g)].empty())
      return library->names[static_cast<size_t>(g)];
    return "group" + std::to_string(g);
  };
  std::string head;
  if (library && !library->obj_mtllib.empty()) head = "mtllib " + library->obj_mtllib + '\n';
  size_t group_bytes = 0;
  for (int g = -1; int f : groups)  // as the faces are written below
    if (f != g) {
      g = f;
      group_bytes += 8 + (g < 0 ? 0 : group_name(g).size());
    }
  const size_t per_vertex = 3 * kNumber + 3 + (color ? 3 * kFloat : 0) +
                            (uv ? 2 * kNumber + 5 : 0) + (normal ? 3 * kNumber + 5 : 0);
  const size_t per_corner = 12 + (uv || corner ? 13 : 0) + (normal ? 13 : 1);
  std::string out;
  out.resize(head.size() + mesh.n_vertices() * per_vertex + vts.size() * (2 * kNumber + 5) +
             mesh.n_faces() * (3 * per_corner + 3) + group_bytes + 16);
  char* p = out.data();
  char* const end = out.data() + out.size();
  p = std::copy(head.begin(), head.end(), p);
  for (auto v : mesh.vertices()) {
    const Vec3& x = mesh.point(v);
    *p++ = 'v';
    for (int k = 0; k < 3; ++k) {
      *p++ = ' ';
      p = std::to_chars(p, end, x[k]).ptr;
    }
    if (color) {  // `v x y z r g b`: the float channels in their shortest form; alpha is dropped
      const auto& c = mesh.color(v);
      for (int k = 0; k < 3; ++k) {
        *p++ = ' ';
        p = std::to_chars(p, end, c[k]).ptr;
      }
    }
    *p++ = '\n';
  }
  const auto write_vt = [&](const Eigen::Vector2d& t) {
    *p++ = 'v';
    *p++ = 't';
    for (int k = 0; k < 2; ++k) {
      *p++ = ' ';
      p = std::to_chars(p, end, t[k]).ptr;
    }
    *p++ = '\n';
  };
  if (uv)
    for (auto v : mesh.vertices()) write_vt(mesh.texcoord2D(v));
  for (const Eigen::Vector2d& t : vts) write_vt(t);
  if (normal)
    for (auto v : mesh.vertices()) {
      const Vec3& n = mesh.normal(v);
      *p++ = 'v';
      *p++ = 'n';
      for (int k = 0; k < 3; ++k) {
        *p++ = ' ';
        p = std::to_chars(p, end, n[k]).ptr;
      }
      *p++ = '\n';
    }
  int group = -1;
  for (auto f : mesh.faces()) {
    if (!groups.empty() && groups[static_cast<size_t>(f.idx())] != group) {
      group = groups[static_cast<size_t>(f.idx())];
      const std::string line = group < 0 ? "usemtl\n" : "usemtl " + group_name(group) + '\n';
      p = std::copy(line.begin(), line.end(), p);
    }
    *p++ = 'f';
    int i = 0;
    for (auto v : mesh.fv_range(f)) {
      *p++ = ' ';
      // One vt / vn per vertex, of the vertex's index: `a`, `a/a`, `a//a` or `a/a/a`; corner
      // UVs: `a/t` or `a/t/a`.
      char* const a = p;
      p = std::to_chars(p, end, v.idx() + 1).ptr;
      const size_t len = static_cast<size_t>(p - a);
      if (uv || corner || normal) *p++ = '/';
      if (uv) {
        std::memmove(p, a, len);
        p += len;
      } else if (corner) {
        p = std::to_chars(p, end, vt_of[3 * static_cast<size_t>(f.idx()) + static_cast<size_t>(i)] + 1).ptr;
      }
      if (normal) {
        *p++ = '/';
        std::memmove(p, a, len);
        p += len;
      }
      ++i;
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

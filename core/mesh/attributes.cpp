#include "core/mesh/attributes.h"

#include <cmath>
#include <cstring>
#include <string>
#include <unordered_map>

#include "core/mesh/position_key.h"
#include "core/util/errors.h"

namespace remesh {

VertexFields vertex_fields(const TriMesh& mesh) {
  VertexFields f;
  f.color = mesh.has_vertex_colors();
  f.uv = mesh.has_vertex_texcoords2D();
  f.normal = mesh.has_vertex_normals();
  if (f.empty()) return f;
  f.values.resize(mesh.n_vertices() * static_cast<size_t>(f.channels()));
  for (auto v : mesh.vertices()) {
    double* r = f.row(static_cast<size_t>(v.idx()));
    if (f.color) {
      const auto& c = mesh.color(v);
      for (int i = 0; i < 4; ++i) *r++ = c[i];
    }
    if (f.uv) {
      const auto& t = mesh.texcoord2D(v);
      *r++ = t[0];
      *r++ = t[1];
    }
    if (f.normal) {
      const auto& n = mesh.normal(v);
      for (int i = 0; i < 3; ++i) *r++ = n[i];
    }
  }
  return f;
}

void drop_vertex_fields(TriMesh& mesh) {
  while (mesh.has_vertex_colors()) mesh.release_vertex_colors();
  while (mesh.has_vertex_texcoords2D()) mesh.release_vertex_texcoords2D();
  while (mesh.has_vertex_normals()) mesh.release_vertex_normals();
  while (mesh.has_halfedge_texcoords2D()) mesh.release_halfedge_texcoords2D();
  set_face_groups(mesh, {});
  set_material_library(mesh, nullptr);
}

bool has_corner_uvs(const TriMesh& mesh) { return mesh.has_halfedge_texcoords2D(); }

std::vector<std::array<Eigen::Vector2d, 3>> corner_uvs(const TriMesh& mesh) {
  std::vector<std::array<Eigen::Vector2d, 3>> uvs;
  if (!mesh.has_halfedge_texcoords2D()) return uvs;
  uvs.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    // fv_range yields to_vertex of halfedge_handle(f), then of its next halfedges.
    auto h = mesh.halfedge_handle(f);
    for (int i = 0; i < 3; ++i, h = mesh.next_halfedge_handle(h))
      uvs[static_cast<size_t>(f.idx())][static_cast<size_t>(i)] = mesh.texcoord2D(h);
  }
  return uvs;
}

void set_corner_uvs(TriMesh& mesh, const std::vector<std::array<Eigen::Vector2d, 3>>& uvs) {
  while (mesh.has_halfedge_texcoords2D()) mesh.release_halfedge_texcoords2D();
  if (uvs.empty()) return;
  if (uvs.size() != mesh.n_faces())
    throw InvalidInput("corner texture coordinates: " + std::to_string(uvs.size()) +
                       " faces' worth for " + std::to_string(mesh.n_faces()) + " faces");
  mesh.request_halfedge_texcoords2D();
  for (auto h : mesh.halfedges()) mesh.set_texcoord2D(h, Eigen::Vector2d::Zero());
  for (auto f : mesh.faces()) {
    auto h = mesh.halfedge_handle(f);
    for (int i = 0; i < 3; ++i, h = mesh.next_halfedge_handle(h))
      mesh.set_texcoord2D(h, uvs[static_cast<size_t>(f.idx())][static_cast<size_t>(i)]);
  }
}

namespace {
constexpr const char* kGroupProperty = "remesh:group";
constexpr const char* kLibraryProperty = "remesh:materials";
using Library = std::shared_ptr<const MaterialLibrary>;
}  // namespace

bool has_face_groups(const TriMesh& mesh) {
  OpenMesh::FPropHandleT<int> p;
  return mesh.get_property_handle(p, kGroupProperty);
}

std::vector<int> face_groups(const TriMesh& mesh) {
  OpenMesh::FPropHandleT<int> p;
  std::vector<int> g;
  if (!mesh.get_property_handle(p, kGroupProperty)) return g;
  g.resize(mesh.n_faces());
  for (auto f : mesh.faces()) g[static_cast<size_t>(f.idx())] = mesh.property(p, f);
  return g;
}

void set_face_groups(TriMesh& mesh, const std::vector<int>& groups) {
  OpenMesh::FPropHandleT<int> p;
  const bool had = mesh.get_property_handle(p, kGroupProperty);
  if (groups.empty()) {
    if (had) mesh.remove_property(p);
    return;
  }
  if (groups.size() != mesh.n_faces())
    throw InvalidInput("face groups: " + std::to_string(groups.size()) + " for " +
                       std::to_string(mesh.n_faces()) + " faces");
  if (!had) mesh.add_property(p, kGroupProperty);
  for (auto f : mesh.faces()) mesh.property(p, f) = groups[static_cast<size_t>(f.idx())];
}

std::shared_ptr<const MaterialLibrary> material_library(const TriMesh& mesh) {
  OpenMesh::MPropHandleT<Library> p;
  return mesh.get_property_handle(p, kLibraryProperty) ? mesh.property(p) : nullptr;
}

void set_material_library(TriMesh& mesh, std::shared_ptr<const MaterialLibrary> library) {
  OpenMesh::MPropHandleT<Library> p;
  const bool had = mesh.get_property_handle(p, kLibraryProperty);
  if (!library) {
    if (had) mesh.remove_property(p);
    return;
  }
  if (!had) mesh.add_property(p, kLibraryProperty);
  mesh.property(p) = std::move(library);
}

std::vector<std::pair<int, int>> attribute_border_edges(const TriMesh& mesh) {
  return attribute_border_edges(mesh, corner_uvs(mesh), face_groups(mesh));
}

std::vector<std::pair<int, int>> attribute_border_edges(
    const TriMesh& mesh, const std::vector<std::array<Eigen::Vector2d, 3>>& uvs,
    const std::vector<int>& groups) {
  std::vector<std::pair<int, int>> edges;
  if (uvs.empty() && groups.empty()) return edges;
  // The UV of the corner of face(h) at to_vertex(h): entry i of the face, i the steps from
  // halfedge_handle(face) to h (the fv order).
  const auto corner = [&](HalfedgeHandle h) -> const Eigen::Vector2d& {
    const FaceHandle f = mesh.face_handle(h);
    size_t i = 0;
    for (auto g = mesh.halfedge_handle(f); g != h && i < 2; g = mesh.next_halfedge_handle(g)) ++i;
    return uvs[static_cast<size_t>(f.idx())][i];
  };
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    bool border = !groups.empty() && groups[static_cast<size_t>(mesh.face_handle(h0).idx())] !=
                                         groups[static_cast<size_t>(mesh.face_handle(h1).idx())];
    if (!border && !uvs.empty()) {
      // h0 runs a -> b, h1 runs b -> a: the corners at b are h0 and prev(h1), at a prev(h0)
      // and h1.
      border = corner(h0) != corner(mesh.prev_halfedge_handle(h1)) ||
               corner(mesh.prev_halfedge_handle(h0)) != corner(h1);
    }
    if (border)
      edges.emplace_back(mesh.from_vertex_handle(h0).idx(), mesh.to_vertex_handle(h0).idx());
  }
  return edges;
}

bool has_vertex_fields(const TriMesh& mesh) {
  return mesh.has_vertex_colors() || mesh.has_vertex_texcoords2D() || mesh.has_vertex_normals();
}

void set_vertex_fields(TriMesh& mesh, const VertexFields& f) {
  if (!f.empty() && f.size() != mesh.n_vertices())
    throw InvalidInput("vertex attributes: " + std::to_string(f.size()) + " rows for " +
                       std::to_string(mesh.n_vertices()) + " vertices");
  while (mesh.has_vertex_colors()) mesh.release_vertex_colors();
  while (mesh.has_vertex_texcoords2D()) mesh.release_vertex_texcoords2D();
  while (mesh.has_vertex_normals()) mesh.release_vertex_normals();
  if (f.empty()) return;
  if (f.color) mesh.request_vertex_colors();
  if (f.uv) mesh.request_vertex_texcoords2D();
  if (f.normal) mesh.request_vertex_normals();
  for (auto v : mesh.vertices()) {
    const double* r = f.row(static_cast<size_t>(v.idx()));
    if (f.color) {
      mesh.set_color(v, OpenMesh::Vec4f(static_cast<float>(r[0]), static_cast<float>(r[1]),
                                        static_cast<float>(r[2]), static_cast<float>(r[3])));
      r += 4;
    }
    if (f.uv) {
      mesh.set_texcoord2D(v, Eigen::Vector2d(r[0], r[1]));
      r += 2;
    }
    if (f.normal) mesh.set_normal(v, Vec3(r[0], r[1], r[2]));
  }
}

VertexFields fields_by_position(const VertexFields& fields, const std::vector<Vec3>& points,
                                const TriMesh& to) {
  VertexFields out;
  out.color = fields.color;
  out.uv = fields.uv;
  out.normal = fields.normal;
  if (fields.empty()) return out;
  if (fields.size() != points.size())
    throw InvalidInput("vertex attributes: " + std::to_string(fields.size()) + " rows for " +
                       std::to_string(points.size()) + " points");
  const size_t k = static_cast<size_t>(fields.channels());
  std::unordered_map<PositionKey, size_t, PositionKeyHash> first;
  first.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) first.emplace(PositionKey(points[i]), i);
  out.values.assign(to.n_vertices() * k, 0.0);
  std::vector<char> found(to.n_vertices(), 0);
  for (auto v : to.vertices()) {
    const auto it = first.find(PositionKey(to.point(v)));
    if (it == first.end()) continue;
    std::memcpy(out.row(static_cast<size_t>(v.idx())), fields.row(it->second), k * sizeof(double));
    found[static_cast<size_t>(v.idx())] = 1;
  }
  // A position no point has (not made by the steps this serves): the mean of the neighbours
  // that were found, else the first row.
  for (auto v : to.vertices()) {
    if (found[static_cast<size_t>(v.idx())]) continue;
    double* r = out.row(static_cast<size_t>(v.idx()));
    int n = 0;
    for (auto w : to.vv_range(v))
      if (found[static_cast<size_t>(w.idx())]) {
        const double* s = out.row(static_cast<size_t>(w.idx()));
        for (size_t c = 0; c < k; ++c) r[c] += s[c];
        ++n;
      }
    if (n > 0)
      for (size_t c = 0; c < k; ++c) r[c] /= n;
    else
      std::memcpy(r, fields.row(0), k * sizeof(double));
  }
  return out;
}

float round_to_8bit(double c) { return static_cast<float>(std::round(c * 255.0)) / 255.0f; }

bool colors_are_8bit(const VertexFields& f) {
  if (!f.color) return false;
  for (size_t v = 0; v < f.size(); ++v)
    for (int c = 0; c < 4; ++c) {
      const float x = static_cast<float>(f.row(v)[c]);
      if (!(x >= 0 && x <= 1) || round_to_8bit(x) != x) return false;
    }
  return true;
}

}  // namespace remesh

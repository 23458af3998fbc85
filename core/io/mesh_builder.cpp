#include "core/io/mesh_builder.h"

#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <mutex>

#include "core/util/errors.h"

namespace remesh::io::detail {

void check_limits(int64_t n_vertices, int64_t n_faces, const DecodeOptions& options,
                  std::string_view format) {
  if (options.max_vertices > 0 && n_vertices > options.max_vertices)
    throw LimitExceeded(std::string(format) + ": " + std::to_string(n_vertices) +
                        " vertices, more than max_vertices = " +
                        std::to_string(options.max_vertices));
  if (options.max_faces > 0 && n_faces > options.max_faces)
    throw LimitExceeded(std::string(format) + ": " + std::to_string(n_faces) +
                        " faces, more than max_faces = " + std::to_string(options.max_faces));
}

namespace {

/// Removes the last n faces added (the mesh keeps them as deleted until garbage collection).
void delete_last_faces(TriMesh& mesh, size_t n) {
  for (size_t j = 0; j < n; ++j)
    mesh.delete_face(FaceHandle(static_cast<int>(mesh.n_faces() - 1 - j)), false);
}

/// Tries fans of polygon p from its corners 1..k-1. @return true when one could be added.
bool refan_polygon(TriMesh& mesh, const Polygons& polys, size_t p) {
  const int* c = polys.corners.data() + polys.offsets[p];
  const size_t k = polys.offsets[p + 1] - polys.offsets[p];
  for (size_t r = 1; r < k; ++r) {
    size_t added = 0;
    for (size_t i = 1; i + 1 < k; ++i) {
      const auto fh = mesh.add_face(VertexHandle(c[r]), VertexHandle(c[(r + i) % k]),
                                    VertexHandle(c[(r + i + 1) % k]));
      if (!fh.is_valid()) break;
      ++added;
    }
    if (added == k - 2) return true;
    delete_last_faces(mesh, added);
  }
  return false;
}

}  // namespace

TriMesh build_mesh(const std::vector<Vec3>& points, const Triangles& triangles,
                   const WhereFn& where, int index_base, DecodeReport* report,
                   const Polygons* polygons) {
  silence_openmesh();
  const int64_t nv = static_cast<int64_t>(points.size());
  const auto face_text = [&](const std::array<int, 3>& t) {
    return " (vertices " + std::to_string(int64_t{t[0]} + index_base) + " " +
           std::to_string(int64_t{t[1]} + index_base) + " " +
           std::to_string(int64_t{t[2]} + index_base) + ")";
  };
  TriMesh mesh;
  mesh.reserve(points.size(), points.size() + triangles.size(), triangles.size());
  for (const auto& p : points) mesh.add_vertex(p);
  std::vector<char> used(points.size(), 0);
  bool refanned = false;
  for (size_t f = 0; f < triangles.size(); ++f) {  // all indices valid before any add_face
    const auto& t = triangles[f];
    for (int i : t)
      if (i < 0 || i >= nv)
        throw InvalidInput(where(f) + ": vertex index " + std::to_string(int64_t{i} + index_base) +
                           " out of range (" + std::to_string(nv) + " vertices)");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidInput(where(f) + ": degenerate face, repeated vertex index" + face_text(t));
  }
  for (size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    const auto fh = mesh.add_face(VertexHandle(t[0]), VertexHandle(t[1]), VertexHandle(t[2]));
    if (!fh.is_valid() && polygons && !polygons->first_triangle.empty()) {
      // Triangle of a polygon? Then undo its fan so far and try the other fans.
      const auto& ft = polygons->first_triangle;
      const auto it = std::upper_bound(ft.begin(), ft.end(), f);
      if (it != ft.begin()) {
        const size_t p = static_cast<size_t>(it - ft.begin()) - 1;
        const size_t k = polygons->offsets[p + 1] - polygons->offsets[p];
        if (f < ft[p] + k - 2) {
          delete_last_faces(mesh, f - ft[p]);
          refanned = true;
          if (refan_polygon(mesh, *polygons, p)) {
            for (size_t j = ft[p]; j < ft[p] + k - 2; ++j)
              for (int i : triangles[j]) used[i] = 1;
            f = ft[p] + k - 3;  // continue after the polygon
            continue;
          }
        }
      }
    }
    if (!fh.is_valid())
      throw TopologyError(where(f) + ": face" + face_text(t) +
                          " cannot be added to a 2-manifold mesh (non-manifold edge or vertex, "
                          "duplicate face or inconsistent orientation)");
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  if (refanned) mesh.garbage_collection();
  if (report) {
    report->faces_read = static_cast<int64_t>(triangles.size());
    report->vertices_read = nv;
    int64_t isolated = 0;
    for (char u : used) isolated += (u == 0);
    report->isolated_vertices = isolated;
  }
  return mesh;
}

void require_no_deleted(const TriMesh& mesh) {
  if (!mesh.has_vertex_status() || !mesh.has_face_status()) return;
  for (auto v : mesh.all_vertices())
    if (mesh.status(v).deleted())
      throw InvalidInput("encode: mesh has deleted vertices; call garbage_collection() first");
  for (auto f : mesh.all_faces())
    if (mesh.status(f).deleted())
      throw InvalidInput("encode: mesh has deleted faces; call garbage_collection() first");
}

void silence_openmesh() {
  static std::once_flag once;
  std::call_once(once, [] {
    omlog().disable();
    omout().disable();
    omerr().disable();
  });
}

}  // namespace remesh::io::detail

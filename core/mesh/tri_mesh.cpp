#include "core/mesh/tri_mesh.h"

#include <cstring>
#include <string>

#include "core/util/errors.h"

namespace remesh {

static_assert(sizeof(TriMesh) == sizeof(TriMesh::Base), "TriMesh must add no data members");

void TriMesh::swap(TriMesh& other) noexcept {
  if (this == &other) return;
  // See tri_mesh.h: the kernel holds no pointer into itself, so its bytes can change places.
  alignas(TriMesh) unsigned char tmp[sizeof(TriMesh)];
  std::memcpy(tmp, static_cast<const void*>(this), sizeof(TriMesh));
  std::memcpy(static_cast<void*>(this), static_cast<const void*>(&other), sizeof(TriMesh));
  std::memcpy(static_cast<void*>(&other), tmp, sizeof(TriMesh));
}

TriMesh mesh_from_arrays(const std::vector<Vec3>& points,
                         const std::vector<std::array<int, 3>>& faces) {
  TriMesh mesh;
  mesh.reserve(points.size(), faces.size() * 3 / 2, faces.size());
  for (const auto& p : points) mesh.add_vertex(p);
  const int n = static_cast<int>(points.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    for (int i : t)
      if (i < 0 || i >= n)
        throw InvalidInput("face " + std::to_string(f) + ": vertex index " + std::to_string(i) +
                           " out of range [0, " + std::to_string(n) + ")");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidInput("face " + std::to_string(f) + ": repeated vertex index");
    const auto fh = mesh.add_face(VertexHandle(t[0]), VertexHandle(t[1]), VertexHandle(t[2]));
    if (!fh.is_valid())
      throw TopologyError("face " + std::to_string(f) + " (" + std::to_string(t[0]) + ", " +
                          std::to_string(t[1]) + ", " + std::to_string(t[2]) +
                          "): not representable as a 2-manifold (non-manifold edge or vertex, "
                          "duplicate face or inconsistent orientation)");
  }
  return mesh;
}

MeshArrays mesh_to_arrays(const TriMesh& mesh) {
  MeshArrays a;
  a.points.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) a.points.push_back(mesh.point(v));
  a.faces.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int i = 0;
    for (auto v : mesh.fv_range(f)) t[i++] = v.idx();
    a.faces.push_back(t);
  }
  return a;
}

}  // namespace remesh

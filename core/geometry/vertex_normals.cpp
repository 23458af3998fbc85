#include "core/geometry/vertex_normals.h"

#include <cmath>

namespace remesh::geometry {

std::vector<Vec3> area_weighted_normals(const TriMesh& mesh) {
  std::vector<Vec3> normals(mesh.n_vertices(), Vec3::Zero());
  std::vector<Vec3> unit_sum(mesh.n_vertices(), Vec3::Zero());
  for (FaceHandle f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const int a = it->idx(), b = (++it)->idx(), c = (++it)->idx();
    const Vec3& x0 = mesh.point(VertexHandle(a));
    const Vec3 n = (mesh.point(VertexHandle(b)) - x0).cross(mesh.point(VertexHandle(c)) - x0);
    const double len = n.norm();
    for (int i : {a, b, c}) {
      normals[static_cast<size_t>(i)] += n;
      if (len > 0) unit_sum[static_cast<size_t>(i)] += n / len;
    }
  }
  for (size_t i = 0; i < normals.size(); ++i) {
    double len = normals[i].norm();
    if (!(len > 0) || !std::isfinite(len)) {
      normals[i] = unit_sum[i];
      len = normals[i].norm();
    }
    normals[i] = (len > 0 && std::isfinite(len)) ? Vec3(normals[i] / len) : Vec3(0, 0, 1);
  }
  return normals;
}

}  // namespace remesh::geometry

#include "core/refine/refine.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "core/util/errors.h"

namespace remesh::refine {
namespace {

std::array<VertexHandle, 3> face_vertices(const TriMesh& mesh, FaceHandle f) {
  std::array<VertexHandle, 3> v;
  int i = 0;
  for (VertexHandle vh : mesh.fv_range(f)) v[i++] = vh;
  return v;
}

/// Barycentrics of node k of an element of the given order (node order of §8).
Eigen::Vector3d node_bary(int order, int k) {
  if (k < 3) return Eigen::Vector3d::Unit(k);
  if (order == 2) {
    const int e = k - 3;
    Eigen::Vector3d l = Eigen::Vector3d::Zero();
    l[e] = l[(e + 1) % 3] = 0.5;
    return l;
  }
  if (k == 9) return Eigen::Vector3d::Constant(1.0 / 3.0);
  const int e = (k - 3) / 2, s = (k - 3) % 2;  // s = 0: 1/3 from vertex e
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  l[e] = s == 0 ? 2.0 / 3.0 : 1.0 / 3.0;
  l[(e + 1) % 3] = 1.0 - l[e];
  return l;
}

}  // namespace

int shape_functions(int order, const Eigen::Vector3d& l, std::array<double, 10>& n,
                    std::array<double, 10>& dn2, std::array<double, 10>& dn3) {
  // Values and derivatives w.r.t. the barycentrics, then d/dxi2 = d/dl1 - d/dl0, etc.
  std::array<Eigen::Vector3d, 10> g;
  int count = 0;
  if (order == 1) {
    for (int i = 0; i < 3; ++i) n[i] = l[i], g[i] = Eigen::Vector3d::Unit(i);
    count = 3;
  } else if (order == 2) {
    for (int i = 0; i < 3; ++i) {
      n[i] = l[i] * (2 * l[i] - 1);
      g[i] = (4 * l[i] - 1) * Eigen::Vector3d::Unit(i);
      const int j = (i + 1) % 3;
      n[3 + i] = 4 * l[i] * l[j];
      g[3 + i] = 4 * l[j] * Eigen::Vector3d::Unit(i) + 4 * l[i] * Eigen::Vector3d::Unit(j);
    }
    count = 6;
  } else if (order == 3) {
    for (int i = 0; i < 3; ++i) {
      n[i] = 0.5 * l[i] * (3 * l[i] - 1) * (3 * l[i] - 2);
      g[i] = 0.5 * (27 * l[i] * l[i] - 18 * l[i] + 2) * Eigen::Vector3d::Unit(i);
      const int j = (i + 1) % 3;
      // node near i (l_i = 2/3), then near j (l_j = 2/3)
      for (int s = 0; s < 2; ++s) {
        const int p = s == 0 ? i : j, q = s == 0 ? j : i;
        n[3 + 2 * i + s] = 4.5 * l[p] * l[q] * (3 * l[p] - 1);
        g[3 + 2 * i + s] = 4.5 * (6 * l[p] * l[q] - l[q]) * Eigen::Vector3d::Unit(p) +
                           4.5 * (3 * l[p] * l[p] - l[p]) * Eigen::Vector3d::Unit(q);
      }
    }
    n[9] = 27 * l[0] * l[1] * l[2];
    g[9] = 27 * Eigen::Vector3d(l[1] * l[2], l[0] * l[2], l[0] * l[1]);
    count = 10;
  } else {
    throw InvalidInput("refine: order must be 1, 2 or 3, got " + std::to_string(order));
  }
  for (int k = 0; k < count; ++k) {
    dn2[k] = g[k][1] - g[k][0];
    dn3[k] = g[k][2] - g[k][0];
  }
  return count;
}

ElementPoint evaluate_element(const HighOrderMesh& mesh, int e, const Eigen::Vector3d& l) {
  std::array<double, 10> n, d2, d3;
  const int count = shape_functions(mesh.order, l, n, d2, d3);
  const auto& el = mesh.elements[e];
  ElementPoint out{Vec3::Zero(), Vec3::Zero(), Vec3::Zero()};
  for (int k = 0; k < count; ++k) {
    const Vec3& x = mesh.nodes[el[k]];
    out.x += n[k] * x;
    out.j2 += d2[k] * x;
    out.j3 += d3[k] * x;
  }
  return out;
}

const std::array<std::pair<Eigen::Vector3d, double>, 6>& six_point_rule() {
  static const auto rule = [] {
    constexpr double a = 0.445948490915965, wa = 0.223381589678011;
    constexpr double b = 0.091576213509771, wb = 0.109951743655322;
    std::array<std::pair<Eigen::Vector3d, double>, 6> r;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d la = Eigen::Vector3d::Constant(a), lb = Eigen::Vector3d::Constant(b);
      la[i] = 1 - 2 * a;
      lb[i] = 1 - 2 * b;
      r[i] = {la, wa};
      r[3 + i] = {lb, wb};
    }
    return r;
  }();
  return rule;
}

double min_scaled_jacobian(HighOrderMesh& mesh) {
  double jmin = std::numeric_limits<double>::infinity();
  const int nn = mesh.order == 1 ? 3 : mesh.order == 2 ? 6 : 10;
  for (int e = 0; e < static_cast<int>(mesh.elements.size()); ++e) {
    const auto& el = mesh.elements[e];
    const Vec3 nt = (mesh.nodes[el[1]] - mesh.nodes[el[0]]).cross(mesh.nodes[el[2]] - mesh.nodes[el[0]]);
    const double a = nt.norm();
    if (!(a > 0)) {
      jmin = std::min(jmin, 0.0);
      continue;
    }
    auto check = [&](const Eigen::Vector3d& l) {
      const ElementPoint p = evaluate_element(mesh, e, l);
      jmin = std::min(jmin, p.j2.cross(p.j3).dot(nt) / (a * a));
    };
    for (int k = 0; k < nn; ++k) check(node_bary(mesh.order, k));
    for (const auto& [l, w] : six_point_rule()) check(l);
  }
  if (mesh.elements.empty()) jmin = 0;
  mesh.min_jacobian = jmin;
  return jmin;
}

HighOrderMesh linear_elements(const TriMesh& mesh) {
  HighOrderMesh out;
  out.order = 1;
  for (VertexHandle v : mesh.vertices()) out.nodes.push_back(mesh.point(v));
  for (FaceHandle f : mesh.faces()) {
    const auto v = face_vertices(mesh, f);
    out.elements.push_back({v[0].idx(), v[1].idx(), v[2].idx()});
  }
  min_scaled_jacobian(out);
  return out;
}

HighOrderMesh refine_uniform(const fitting::Reconstruction& surface, int order) {
  return refine_uniform(surface.mesh(), surface, order);
}

HighOrderMesh refine_uniform(const TriMesh& mesh, const fitting::Reconstruction& surface, int order) {
  if (order != 2 && order != 3)
    throw InvalidInput("refine: order must be 2 or 3, got " + std::to_string(order));
  HighOrderMesh out;
  out.order = order;
  for (VertexHandle v : mesh.vertices()) out.nodes.push_back(mesh.point(v));
  const int per_edge = order - 1;
  // First node id of each edge, in the canonical direction (lower vertex id first).
  std::vector<int> edge_first(mesh.n_edges());
  for (EdgeHandle e : mesh.edges()) {
    const HalfedgeHandle h = mesh.halfedge_handle(e, 0);
    VertexHandle a = mesh.from_vertex_handle(h), b = mesh.to_vertex_handle(h);
    if (b.idx() < a.idx()) std::swap(a, b);
    edge_first[e.idx()] = static_cast<int>(out.nodes.size());
    for (int k = 1; k <= per_edge; ++k)
      out.nodes.push_back(surface.edge_point(a, b, static_cast<double>(k) / order));
  }
  for (FaceHandle f : mesh.faces()) {
    const auto v = face_vertices(mesh, f);
    std::vector<int> el = {v[0].idx(), v[1].idx(), v[2].idx()};
    for (int i = 0; i < 3; ++i) {
      const VertexHandle a = v[i], b = v[(i + 1) % 3];
      const EdgeHandle e = mesh.edge_handle(mesh.find_halfedge(a, b));
      const int first = edge_first[e.idx()];
      const bool forward = a.idx() < b.idx();
      for (int k = 0; k < per_edge; ++k) el.push_back(first + (forward ? k : per_edge - 1 - k));
    }
    if (order == 3) {
      el.push_back(static_cast<int>(out.nodes.size()));
      out.nodes.push_back(surface.face_point(f, Eigen::Vector3d::Constant(1.0 / 3.0)));
    }
    out.elements.push_back(std::move(el));
  }
  min_scaled_jacobian(out);
  return out;
}

HighOrderMesh refine_uniform(const TriMesh& mesh, int order, int degree) {
  const auto surface = fitting::make_reconstruction(mesh, fitting::ReconstructionKind::walf,
                                                    fitting::FitOptions{.degree = degree});
  return refine_uniform(*surface, order);
}

}  // namespace remesh::refine

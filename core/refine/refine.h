#pragma once
/// @file refine.h
/// Uniform refinement of a linear triangle mesh into 6-node (quadratic) or 10-node (cubic)
/// isoparametric triangles with the extra nodes on the high-order reconstruction
/// (docs/ALGORITHMS.md §8; paper §3.4, via [10]), plus the isoparametric Jacobian check.

#include <array>

#include "core/fitting/reconstruction.h"
#include "core/mesh/tri_mesh.h"
#include "core/refine/high_order_mesh.h"

namespace remesh::refine {

/// Refines the reconstruction's domain mesh (surface.mesh()) to `order` 2 or 3.
/// Nodes: mesh vertices first (node i = vertex i), then per mesh edge its order-1 interior
/// nodes, computed once in the canonical direction (lower vertex id first) at t = k/order
/// with surface.edge_point, then (cubic) one interior node per face at (1/3,1/3,1/3) with
/// surface.face_point. Elements list nodes in Gmsh/VTK order: vertices, edge nodes along
/// 0->1, 1->2, 2->0 (reversed where the element runs against the canonical direction),
/// interior node. min_jacobian is set by min_scaled_jacobian.
/// @throws InvalidInput if order is not 2 or 3.
HighOrderMesh refine_uniform(const fitting::Reconstruction& surface, int order);
/// The same for `mesh`, whose handles are the reconstruction's (its domain mesh, or the first
/// vertices of a one-sided fit's cut mesh).
HighOrderMesh refine_uniform(const TriMesh& mesh, const fitting::Reconstruction& surface, int order);

/// Convenience: WALF of degree `degree` built on `mesh` (no deleted elements).
HighOrderMesh refine_uniform(const TriMesh& mesh, int order, int degree);

/// Converts a linear mesh to HighOrderMesh (order 1, 3-node elements).
HighOrderMesh linear_elements(const TriMesh& mesh);

/// Lagrange shape functions of the 3-, 6- or 10-node triangle at barycentrics l (node order
/// as above) and their derivatives w.r.t. xi2, xi3 (xi1 = 1 - xi2 - xi3).
/// @return the number of nodes (3, 6, 10).
int shape_functions(int order, const Eigen::Vector3d& l, std::array<double, 10>& n,
                    std::array<double, 10>& dn2, std::array<double, 10>& dn3);

/// Position and Jacobian columns of element `e` at barycentrics l.
struct ElementPoint {
  Vec3 x, j2, j3;
};
ElementPoint evaluate_element(const HighOrderMesh& mesh, int e, const Eigen::Vector3d& l);

/// The 6-point degree-4 quadrature rule on the triangle (barycentrics; weights sum to 1).
const std::array<std::pair<Eigen::Vector3d, double>, 6>& six_point_rule();

/// Minimum over elements, nodes and the 6 quadrature points of the scaled Jacobian
/// (J_xi2 x J_xi3) . n_t / |(x1 - x0) x (x2 - x0)|, n_t the unit normal of the flat corner
/// triangle (1 for straight-sided elements; <= 0 means an inverted or degenerate element).
/// Also stores it in mesh.min_jacobian.
double min_scaled_jacobian(HighOrderMesh& mesh);

}  // namespace remesh::refine

#pragma once
/// @file isometry_energy.h
/// The isometry energy of a triangle and its derivatives with respect to one vertex
/// (docs/ALGORITHMS.md §4.1-4.3, paper eq. (1)).

#include "core/mesh/tri_mesh.h"

namespace remesh::optimize {

using Mat3 = Eigen::Matrix3d;

/// Energy, gradient and Hessian of one triangle's isometry energy with respect to x1.
struct VertexEnergy {
  double energy = 0;             ///< E = (1/sqrt 3) S / A, A twice the area
  Vec3 gradient = Vec3::Zero();  ///< dE/dx1
  Mat3 hessian = Mat3::Zero();   ///< d2E/dx1^2 (symmetric)
  bool valid = false;            ///< false for a degenerate triangle (A = 0): all zero
};

/// Isometry energy E_theta of triangle (x1, x2, x3) and its derivatives with respect to x1
/// (§4.2, §4.3). The other vertices' derivatives follow by cyclic permutation:
/// call with (x2, x3, x1) or (x3, x1, x2). E >= 2 with equality iff equilateral.
/// @return valid = false (and zeros) for a degenerate triangle.
VertexEnergy vertex_energy(const Vec3& x1, const Vec3& x2, const Vec3& x3);

/// Sum of the isometry energies of all faces (+inf if a face is degenerate).
double total_energy(const TriMesh& mesh);

/// Per-vertex assembly (§4.4): sum of the gradients and Hessians of the incident triangles
/// with respect to the vertex. Faces are taken with the mesh's orientation.
struct VertexDerivatives {
  Vec3 gradient = Vec3::Zero();
  Mat3 hessian = Mat3::Zero();
  bool valid = true;  ///< false when an incident triangle is degenerate
};
VertexDerivatives assemble_vertex(const TriMesh& mesh, VertexHandle v);

}  // namespace remesh::optimize

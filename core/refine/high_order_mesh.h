#pragma once
/// @file high_order_mesh.h
/// The refine stage's output type; the pipeline's JobResult carries it, so it is defined here,
/// below the pipeline.

#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::refine {

/// 6-/10-node elements of a refined (curved) mesh: nodes per element in Gmsh/VTK order.
struct HighOrderMesh {
  int order = 1;
  std::vector<Vec3> nodes;
  std::vector<std::vector<int>> elements;
  double min_jacobian = 0;  ///< minimum scaled Jacobian found at nodes and quadrature points
};

}  // namespace remesh::refine

#pragma once
/// @file stencil.h
/// Compact mesh adjacency and k-ring / (k+1/2)-ring stencils (docs/ALGORITHMS.md §1.3).

#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {

/// CSR adjacency of a triangle mesh, indices = OpenMesh handle indices.
struct MeshAdjacency {
  std::vector<std::array<int, 3>> faces;  ///< face vertices in the face's (fv_range) order
  std::vector<int> vv_offset, vv;         ///< neighbours of each vertex, rotation order
  std::vector<int> vf_offset, vf;         ///< incident faces of each vertex, rotation order

  /// @pre no deleted elements.
  static MeshAdjacency build(const TriMesh& mesh);
  int num_vertices() const { return static_cast<int>(vv_offset.size()) - 1; }
  int valence(int v) const { return vv_offset[v + 1] - vv_offset[v]; }
};

/// Default stencil ring of §1.3: (d+1)/2 (noise-free) or d/2+1 (noisy).
double default_ring(int degree, bool noisy);
/// Minimum stencil size of §1.3: 5 9 15 23 32 42 for d = 1..6.
int min_points(int degree);

/// Builds rings by BFS with a visited-stamp array (no per-call allocation once warm).
/// One instance per thread.
class StencilBuilder {
 public:
  explicit StencilBuilder(const MeshAdjacency& adjacency);
  /// The `ring`-ring of v without v, in BFS discovery order, truncated to max_points.
  /// @param ring 1, 1.5, 2, 2.5, ... (values are rounded down to a multiple of 0.5).
  void build(int v, double ring, std::vector<int>& out, int max_points = 128);

 private:
  const MeshAdjacency* adj_;
  std::vector<uint32_t> stamp_;
  uint32_t gen_ = 0;
  std::vector<int> all_;
  std::vector<size_t> layer_start_;  ///< offsets in all_ where each layer after the centre begins
};

}  // namespace remesh::fitting

#pragma once
/// @file vertex_grid.h
/// Uniform grid over a point set for nearest-point queries (used by locate_global).

#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {

class VertexGrid {
 public:
  /// @param cell_size target cell edge (e.g. the mean edge length); enlarged so that the grid
  ///        has at most ~2 cells per point.
  VertexGrid(const std::vector<Vec3>& points, double cell_size);
  /// Indices of the (up to) k nearest points to p, nearest first.
  void nearest(const Vec3& p, int k, std::vector<int>& out) const;

 private:
  int cell_index(int x, int y, int z) const { return (z * dims_[1] + y) * dims_[0] + x; }
  const std::vector<Vec3>* points_;
  Vec3 origin_;
  double cell_ = 1;
  int dims_[3] = {1, 1, 1};
  std::vector<int> offset_, items_;
};

}  // namespace remesh::fitting

#include "core/fitting/vertex_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace remesh::fitting {

VertexGrid::VertexGrid(const std::vector<Vec3>& points, double cell_size) : points_(&points) {
  Eigen::AlignedBox3d box;
  for (const auto& p : points) box.extend(p);
  if (points.empty()) box.extend(Vec3::Zero());
  const Vec3 ext = box.sizes();
  const double max_cells = 2.0 * static_cast<double>(std::max<size_t>(points.size(), 1));
  double cell = cell_size > 0 ? cell_size : std::max(ext.maxCoeff(), 1e-300);
  for (;;) {
    double total = 1;
    for (int a = 0; a < 3; ++a) total *= std::floor(ext[a] / cell) + 1;
    if (total <= max_cells) break;
    cell *= 1.25;
  }
  cell_ = cell;
  origin_ = box.min();
  for (int a = 0; a < 3; ++a) dims_[a] = static_cast<int>(std::floor(ext[a] / cell)) + 1;
  const int ncell = dims_[0] * dims_[1] * dims_[2];
  std::vector<int> cell_of(points.size());
  offset_.assign(ncell + 1, 0);
  for (size_t i = 0; i < points.size(); ++i) {
    int c[3];
    for (int a = 0; a < 3; ++a)
      c[a] = std::clamp(static_cast<int>((points[i][a] - origin_[a]) / cell_), 0, dims_[a] - 1);
    cell_of[i] = cell_index(c[0], c[1], c[2]);
    ++offset_[cell_of[i] + 1];
  }
  for (int i = 0; i < ncell; ++i) offset_[i + 1] += offset_[i];
  items_.resize(points.size());
  std::vector<int> fill(offset_.begin(), offset_.end() - 1);
  for (size_t i = 0; i < points.size(); ++i) items_[fill[cell_of[i]]++] = static_cast<int>(i);
}

void VertexGrid::nearest(const Vec3& p, int k, std::vector<int>& out) const {
  out.clear();
  if (items_.empty() || k <= 0) return;
  // Sorted by (distance, index), size <= k; a thread's buffer is reused (no allocation per
  // query: the nearest vertex is asked for every located point).
  thread_local std::vector<std::pair<double, int>> best;
  best.clear();
  int c[3];
  double x[3];  // p in cell units
  for (int a = 0; a < 3; ++a) {
    x[a] = (p[a] - origin_[a]) / cell_;
    c[a] = x[a] < 0 ? 0 : (x[a] >= dims_[a] ? dims_[a] - 1 : static_cast<int>(x[a]));
  }
  // After shell s (the block of cells c - s .. c + s), no point left is nearer to p than the
  // block's nearest side beyond which the grid has cells: at least s cells, and up to s + 1
  // (a point found near the middle of p's cell ends the search there instead of after 27
  // cells). Infinite once the block holds the whole grid.
  auto margin = [&](int s) {
    double m = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (c[a] - s > 0) m = std::min(m, x[a] - (c[a] - s));
      if (c[a] + s < dims_[a] - 1) m = std::min(m, (c[a] + s + 1) - x[a]);
    }
    return m * cell_;
  };
  const int max_shell = std::max({dims_[0], dims_[1], dims_[2]});
  auto visit = [&](int x, int y, int z) {
    const int ci = cell_index(x, y, z);
    for (int i = offset_[ci]; i < offset_[ci + 1]; ++i) {
      const int idx = items_[i];
      const double d2 = ((*points_)[idx] - p).squaredNorm();
      if (static_cast<int>(best.size()) == k && d2 >= best.back().first) continue;
      auto it = std::upper_bound(best.begin(), best.end(), std::make_pair(d2, idx));
      best.insert(it, {d2, idx});
      if (static_cast<int>(best.size()) > k) best.pop_back();
    }
  };
  for (int s = 0; s <= max_shell; ++s) {
    for (int z = c[2] - s; z <= c[2] + s; ++z) {
      if (z < 0 || z >= dims_[2]) continue;
      for (int y = c[1] - s; y <= c[1] + s; ++y) {
        if (y < 0 || y >= dims_[1]) continue;
        const bool face = std::abs(z - c[2]) == s || std::abs(y - c[1]) == s;
        if (face) {
          for (int x = std::max(c[0] - s, 0); x <= std::min(c[0] + s, dims_[0] - 1); ++x)
            visit(x, y, z);
        } else {
          if (c[0] - s >= 0) visit(c[0] - s, y, z);
          if (s > 0 && c[0] + s < dims_[0]) visit(c[0] + s, y, z);
        }
      }
    }
    if (static_cast<int>(best.size()) == k) {
      const double bound = margin(s);
      if (best.back().first < bound * bound) break;
    }
  }
  for (const auto& b : best) out.push_back(b.second);
}

}  // namespace remesh::fitting

#pragma once
/// @file disjoint_sets.h
/// Union-find over the integers 0..n-1, for grouping elements into connected pieces (mesh
/// validation and repair: boundary loops, vertex fans, components; features: crease pieces,
/// sectors of a vertex cut along feature edges).

#include <algorithm>
#include <cstddef>
#include <numeric>
#include <vector>

namespace remesh {

/// Disjoint sets with path halving; the representative of a set is its smallest element.
class DisjointSets {
 public:
  /// n singletons {0}, ..., {n - 1}.
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }

  /// The representative (smallest element) of i's set.
  /// @pre 0 <= i < n.
  int find(int i) {
    while (parent_[static_cast<size_t>(i)] != i) {
      int& p = parent_[static_cast<size_t>(i)];
      p = parent_[static_cast<size_t>(p)];
      i = p;
    }
    return i;
  }

  /// Merges the sets of a and b.
  /// @pre 0 <= a, b < n.
  void unite(int a, int b) {
    a = find(a);
    b = find(b);
    if (a != b) parent_[static_cast<size_t>(std::max(a, b))] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

}  // namespace remesh

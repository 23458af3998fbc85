#pragma once
/// @file boundary_slide.h
/// Open boundaries in optimization [ours]: boundary vertices slide along a high-order
/// reconstruction of the input's boundary curves instead of staying frozen. Each boundary loop
/// of the reference mesh is a closed polyline parameterized by arc length; a point of the
/// curve at parameter s is the cubic Lagrange interpolant of the four polyline points around s
/// (O(h^4) for a smooth boundary), one-sided next to a corner (a vertex where the boundary
/// turns by more than corner_deg), which never moves. A vertex moves to the parameter midway
/// between its two boundary neighbours (equal boundary edges), or halfway there, only if no
/// incident triangle flips and the worst incident angle does not get smaller.

#include <cstdint>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::optimize {

class BoundaryCurves {
 public:
  /// The boundary loops of `reference`; its boundary vertices get their loop and parameter.
  explicit BoundaryCurves(const TriMesh& reference, double corner_deg = 30);

  struct Param {
    int loop = -1;      ///< -1: not on a boundary loop
    double s = 0;       ///< arc length along the loop
    bool corner = false;
  };
  /// Per vertex of the reference (by index).
  const std::vector<Param>& params() const { return params_; }
  /// The point of loop `loop` at parameter s (periodic in the loop's length).
  Vec3 evaluate(int loop, double s) const;
  double length(int loop) const { return loops_[static_cast<size_t>(loop)].length; }
  size_t n_loops() const { return loops_.size(); }

 private:
  struct Loop {
    std::vector<Vec3> points;
    std::vector<double> s;        ///< arc length at each point (s[0] = 0)
    std::vector<char> corner;
    double length = 0;
  };
  std::vector<Loop> loops_;
  std::vector<Param> params_;
};

struct BoundarySlideResult {
  int64_t moved = 0;
  double max_displacement = 0;
};

/// One sliding sweep over the boundary vertices of `mesh`, which must have the reference's
/// vertices (same indices; flips allowed). `params` (start: curves.params()) is updated to
/// the vertices' new parameters.
BoundarySlideResult slide_boundary(TriMesh& mesh, const BoundaryCurves& curves,
                                   std::vector<BoundaryCurves::Param>& params);

}  // namespace remesh::optimize

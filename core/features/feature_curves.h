#pragma once
/// @file feature_curves.h
/// High-order reconstruction of a mesh's feature curves [ours]: every chain of feature edges
/// between two corners (or a closed loop without corner) is parameterized by chord length and
/// evaluated by local Lagrange interpolation of degree max(3, d) through the chain's vertices
/// around the parameter (one-sided at the chain's ends: never across a corner), so points on
/// a smooth crease or boundary converge at O(h^(max(3,d)+1)) where chord points are O(h^2).

#include <limits>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::features {

class FeatureCurves {
 public:
  /// The chains of `mesh`'s feature model (features.h). @pre no deleted elements.
  explicit FeatureCurves(const TriMesh& mesh, int degree = 3);

  struct Point {
    int chain = -1;  ///< -1: none found
    double s = 0;    ///< chord-length parameter along the chain
    double dist = std::numeric_limits<double>::infinity();  ///< to the chain's polyline
  };
  size_t size() const { return chains_.size(); }
  bool closed(int c) const { return chain(c).closed; }
  double length(int c) const { return chain(c).length; }
  /// The curve point of chain c at parameter s (periodic for closed chains, clamped to
  /// [0, length] for open ones).
  Vec3 evaluate(int c, double s) const;
  /// The nearest chain to p and p's parameter on it (foot on the polyline).
  Point locate(const Vec3& p) const;
  /// p's parameter on chain c.
  Point locate_on(int c, const Vec3& p) const;
  /// s1 - s0 along chain c (for closed chains the shorter way, signed).
  double difference(int c, double s0, double s1) const;
  /// Parameter of the midpoint between s0 and s1 on chain c.
  double midpoint(int c, double s0, double s1) const;

 private:
  struct Chain {
    std::vector<Vec3> points;
    std::vector<double> s;  ///< chord length at each point; closed: length at the wrap
    bool closed = false;
    double length = 0;
  };
  const Chain& chain(int c) const { return chains_[static_cast<size_t>(c)]; }
  std::vector<Chain> chains_;
  int degree_ = 3;
};

/// The midpoint of feature edge e on the curve through the mesh's own feature vertices: the
/// cubic through the edge's ends and their curve neighbours (chord-length parameters), one
/// neighbour dropped at a corner, straight between two corners.
Vec3 feature_edge_point(const TriMesh& mesh, EdgeHandle e);

struct SlideResult {
  int64_t moved = 0;
  double max_displacement = 0;
};

/// One sweep that moves every feature vertex that is not a corner along `curves`: to the
/// candidate parameter (midway between its two curve neighbours, half of that step, or 10 or
/// 20 % of the shorter neighbour distance either way) whose worst incident angle is largest,
/// when no incident triangle flips and that angle is not smaller than now. Vertices more than
/// `max_dist` from every chain are left alone.
SlideResult slide_features(TriMesh& mesh, const FeatureCurves& curves, double max_dist);

}  // namespace remesh::features

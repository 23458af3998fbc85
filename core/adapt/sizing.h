#pragma once
/// @file sizing.h
/// Error-driven sizing [ours; the paper's future work]: a target edge length h(x) on a
/// reference reconstruction from its principal curvatures and a tolerance eps on the distance
/// of the output's elements to the surface. A flat triangle inscribed in a surface of
/// curvature k deviates from it by about r_c^2 k / 2 at its circumcentre (r_c = h / sqrt(3)
/// for an equilateral triangle of edge h: h^2 k / 6, where the edge midpoints give h^2 k / 8),
/// and adaptation leaves edges up to 1.5 h (its split length), most under 1.4 h:
/// h = sqrt(6 eps / k) / 1.4 (measured on an ellipsoid, 1 : 2.1 : 3.3: the triangles end within
/// 0.65-0.8 eps with 1.5, so 1.4 keeps them within eps with 13 % fewer vertices).
/// Clamped to [min_edge, max_edge], with a gradation limit (neighbouring sizes differ by at most
/// (gradation - 1) x their distance, relative), queried anywhere near the surface.

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::adapt {

struct SizingOptions {
  double tolerance = 0;   ///< eps, absolute (> 0)
  /// Element order of the output: 1 (flat triangles), 2 or 3 (6- and 10-node curved
  /// elements, whose error is C_p k^p h^(p+1): h = (eps / (C_p k^p))^(1/(p+1)) / 1.4).
  int order = 1;
  double min_edge = 0;    ///< 0: 1e-3 x the bounding-box diagonal
  double max_edge = 0;    ///< 0: 0.2 x the bounding-box diagonal
  double gradation = 1.5; ///< > 1: h may grow by (gradation - 1) x the distance travelled
};

/// Target edge length at `p` (thread-safe queries).
class SizingField {
 public:
  /// Per-vertex sizes on the reference's mesh (`reference` must outlive the field).
  /// @throws InvalidInput for a tolerance <= 0, min_edge > max_edge or gradation <= 1.
  SizingField(const fitting::SurfaceFitter& reference, const SizingOptions& options);
  /// h at a point near the surface: the reference's vertex sizes blended in its parent triangle.
  double operator()(const Vec3& p) const;
  const std::vector<double>& vertex_sizes() const { return h_; }
  double min_size() const { return h_min_; }
  double max_size() const { return h_max_; }
  /// Mean of 1/h^2 over the reference's area, the vertex count it predicts (~ 2/sqrt(3) per h^2).
  double predicted_vertices() const { return predicted_; }
  /// A region whose size must shrink: the reference's vertices within `radius` of `centre`
  /// (reached through mesh edges from the triangle `centre` lies on).
  struct Shrink {
    Vec3 centre;
    double radius = 0;
    double factor = 1;  ///< in (0, 1)
  };
  /// A posteriori correction: the sizes in every region are multiplied by its factor (the
  /// smallest one per vertex wins), never below min_edge; then the gradation limit is applied
  /// again. (A region must cover the element: shrinking only the vertices of the triangles
  /// under a few points was undone by the gradation within a few of the reference's edges.)
  void shrink(const std::vector<Shrink>& regions);

 private:
  void grade_and_summarize();

  const fitting::SurfaceFitter* ref_;
  std::vector<double> h_;
  double lo_ = 0, gradation_ = 1.5;
  double h_min_ = 0, h_max_ = 0, predicted_ = 0;
};

/// The size near short feature edges that no contraction can remove [ours]: interior feature
/// edges (creases, UV seams; not open boundaries, whose corners may go) shorter than
/// `short_len` whose two ends both stay (curve ends, junctions, crease corners). A triangle on
/// such an edge of length l with its apex an edge h away has an angle of about l / h at the
/// apex, so near it the size grows from l at the edge's midpoint by `gradation` x the
/// distance: size(p) = min over the edges of l + gradation |p - midpoint|, and h where none
/// is that close. Measured on spot with its UV seams (junctions 0.15 h apart): adapted min
/// angle 14.0 -> 24.2 deg, the other real meshes unchanged.
class ShortFeatureSizing {
 public:
  ShortFeatureSizing(const TriMesh& mesh, double h, double short_len, double gradation);
  bool empty() const { return edges_.empty(); }
  size_t size() const { return edges_.size(); }
  double operator()(const Vec3& p) const;

 private:
  struct Edge {
    Vec3 mid;
    double len;
  };
  int64_t key(const Vec3& p, int dx = 0, int dy = 0, int dz = 0) const;
  double h_, gradation_, cell_;
  std::vector<Edge> edges_;
  std::unordered_map<int64_t, std::vector<int>> grid_;  ///< cell -> edges whose midpoint is in it
};

}  // namespace remesh::adapt

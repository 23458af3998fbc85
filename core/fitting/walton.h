#pragma once
/// @file walton.h
/// Walton–Meek G1 quartic triangular patches (docs/ALGORITHMS.md §9.2, paper ref. [14]): the
/// Table 1 baseline for point placement. Boundary cubics are built from the edge end points
/// and vertex normals (computed in the canonical direction, lower vertex id first, so both
/// triangles of an edge agree bitwise), degree-elevated to quartics, and the three interior
/// control points are Gregory blends of two candidates each, which makes adjacent patches
/// tangent-plane continuous (G1) along shared edges.

#include <array>
#include <memory>
#include <vector>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {

/// Where the patches' vertex normals come from.
/// - mesh: Max's weights (N. Max, 1999), sum over the incident triangles of
///   (e1 x e2) / (|e1|^2 |e2|^2) with e1, e2 the triangle's edges at the vertex, normalized:
///   the most accurate of the classic face-averaged normals (exact on a sphere), but only
///   first-order accurate on irregular meshes, so the patches are second-order accurate and
///   their curvatures do not converge: the paper's baseline (G1 surfaces built from the
///   mesh, as in Frey's remesher; "Walton's method is at most second order accurate").
/// - fitted: the normals of a degree-2 fit (§1.1). The patches are then third-order accurate,
///   like a degree-2 WALF: a hybrid, not the paper's baseline.
/// Measured on torus marching meshes (g = 0.1, 0.05, 0.025), largest centroid distance to the
/// torus: mesh 6.9e-4, 1.6e-4, 6.0e-5 (order 1.76); fitted 1.3e-4, 1.5e-5, 2.7e-6 (2.79).
enum class WaltonNormals { mesh, fitted };

/// Unit vertex normals with Max's weights (see WaltonNormals::mesh), indexed by vertex
/// handle; an isolated vertex (or one whose triangles are all degenerate) gets (0, 0, 0).
std::vector<Vec3> max_weighted_normals(const TriMesh& mesh);

/// Cubic Bezier control points B0..B3 of the boundary curve from P_a to P_b (§9.2).
/// B1-B0 is orthogonal to n_a and B3-B2 to n_b.
/// @pre n_a, n_b unit vectors, P_a != P_b, n_a . n_b > -1.
std::array<Vec3, 4> walton_boundary_cubic(const Vec3& pa, const Vec3& pb, const Vec3& na,
                                          const Vec3& nb);

/// Point and first derivatives of a patch at a parameter point.
struct PatchPoint {
  Vec3 x;      ///< position
  Vec3 d2, d3; ///< derivatives w.r.t. xi2 and xi3 (xi1 = 1 - xi2 - xi3)
  /// Unit normal (d2 x d3 normalized): oriented like the triangle's normal.
  Vec3 normal() const { return d2.cross(d3).normalized(); }
};

/// The Walton–Meek surface of one reference mesh: one quartic patch per triangle.
/// All queries are const and thread-safe.
class WaltonSurface {
 public:
  /// The patches of the fitter's mesh (shared, not copied), whose locate() project() uses.
  /// Vertex normals: the fitter's fitted normals (use a degree-2 fit) or Max's weights.
  explicit WaltonSurface(std::shared_ptr<const fitting::SurfaceFitter> fitter,
                         WaltonNormals normals = WaltonNormals::fitted);
  /// Given unit vertex normals (indexed by vertex handle). project() then needs `locator`
  /// (any fitter of the same mesh, used only for its locate step); it throws
  /// std::logic_error when none was given.
  WaltonSurface(const TriMesh& mesh, std::vector<Vec3> normals,
                std::shared_ptr<const fitting::SurfaceFitter> locator = nullptr);

  const TriMesh& mesh() const { return *mesh_; }
  const Vec3& vertex_normal(VertexHandle v) const { return normals_[v.idx()]; }

  /// Patch point of face f at barycentrics bary = (xi1, xi2, xi3) w.r.t. the face's vertex
  /// order (as returned by fitting::Location). On an edge (a zero barycentric) this equals
  /// the boundary cubic, so the surface is C0 (and G1) across edges.
  Vec3 evaluate(FaceHandle f, const Eigen::Vector3d& bary) const;
  /// Point and derivatives of the patch of f. The derivatives hold the Gregory-blended
  /// interior control points fixed at their value at `bary`; this is exact on the triangle's
  /// edges (where the interior basis functions vanish to first order across the edge).
  PatchPoint evaluate_derivatives(FaceHandle f, const Eigen::Vector3d& bary) const;
  /// Boundary-cubic point of the edge a-b at parameter t (0 -> a, 1 -> b).
  /// @pre a, b adjacent vertices of the reference mesh.
  Vec3 evaluate_edge(VertexHandle a, VertexHandle b, double t) const;
  /// Locates p from `near` (SurfaceFitter::locate) and evaluates the patch there.
  /// @throws std::logic_error if constructed without a locator.
  Vec3 project(VertexHandle near, const Vec3& p) const;

  /// The 15 quartic control points of face f at barycentrics bary (interior points blended
  /// for that bary). Index (i,j,k) with i+j+k = 4 is stored at `quartic_index(i, j)`.
  std::array<Vec3, 15> control_points(FaceHandle f, const Eigen::Vector3d& bary) const;
  static constexpr int quartic_index(int i, int j) {
    // rows by i = 4..0, within a row j = 4-i..0
    return (4 - i) * (5 - i) / 2 + (4 - i - j);
  }

 private:
  std::array<Vec3, 4> edge_cubic(VertexHandle a, VertexHandle b) const;

  std::shared_ptr<const TriMesh> mesh_;
  std::vector<Vec3> normals_;
  std::shared_ptr<const fitting::SurfaceFitter> fitter_;
};

}  // namespace remesh::fitting

#pragma once
/// @file surface_fitter.h
/// High-order surface reconstruction (docs/ALGORITHMS.md §1-§3): weighted least-squares height
/// fits at every vertex and WALF (weighted averaging of local fittings) blending.
/// Curvature sign convention: measured with the outward normal, convex => H < 0
/// (H = -1/r on a sphere); K independent of orientation; H = (k1 + k2)/2.

#include <atomic>
#include <memory>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {

enum class FitMode { interpolatory, approximating };

struct FitOptions {
  int degree = 2;                       ///< requested fitting degree, 1..6
  FitMode mode = FitMode::interpolatory;  ///< interpolatory fits pass through the vertex
  int normal_refinements = 1;           ///< passes of fitted-normal refinement (§1.1)
  bool safeguard = true;                ///< oscillation guard of §1.7
  bool noisy = false;                   ///< use the larger (d/2+1)-ring stencils
  int threads = 0;                      ///< 0 = the default, resolve_threads
  /// One-sided fits [ours]: the mesh is cut open along its feature edges (features.h) before
  /// fitting, so no stencil and no WALF blend reaches across a crease; a vertex on a crease
  /// gets one fit per side (mesh() is then the cut mesh: its first n vertices are the input's,
  /// the further copies follow). Off: the feature bits are ignored.
  bool one_sided = false;
};

/// One vertex's local fit: frame, degree actually used and coefficients in the factorial
/// monomial basis (ordering of §1.5, c00 first; c00 = 0 when interpolatory).
struct VertexFit {
  Vec3 origin, t1, t2, w;
  int degree_used = 0;
  double ring = 0;          ///< stencil ring actually used (1, 1.5, 2, ...)
  int stencil_size = 0;
  bool too_coarse = false;  ///< some stencil points were dropped (normals > 90 degrees away)
  std::vector<double> coeffs;
  /// q_v(p): the fit's surface point above the projection of p onto the tangent plane.
  Vec3 eval(const Vec3& p) const;
};

/// Differential quantities at a vertex, from its fit (§3).
struct Differential {
  Vec3 normal;          ///< unit normal (outward for outward-oriented meshes)
  double H = 0, K = 0;  ///< mean (average) and Gaussian curvature
  double k1 = 0, k2 = 0;  ///< principal curvatures, k1 >= k2
  Vec3 d1, d2;          ///< principal directions (unit, tangent)
  int degree_used = 0;
};

/// Result of locating a point on the reference mesh (§2.3).
struct Location {
  FaceHandle face;          ///< parent triangle in the reference mesh
  Eigen::Vector3d bary;     ///< barycentrics (xi1, xi2, xi3) w.r.t. the face's vertex order
  double outside = 0;       ///< max(0, -min xi) before clamping
  bool fallback = false;    ///< no triangle contained the point; clamped to the best one
  double height = 0;        ///< offset of p along the interpolated frame normals
};

struct FitStats {
  int64_t vertices = 0;
  int64_t degree_reduced = 0;  ///< fits whose degree_used < requested degree
  int64_t too_coarse = 0;
  int min_degree_used = 0;
};

/// The WALF reconstruction of one reference mesh. Building computes all vertex fits (in
/// parallel); all queries are const and safe to call from many threads.
class SurfaceFitter {
 public:
  /// Copies the mesh (positions and connectivity) so the caller may edit its own mesh.
  /// @pre triangle mesh without deleted elements, no non-manifold vertices.
  explicit SurfaceFitter(const TriMesh& mesh, const FitOptions& options = {});
  ~SurfaceFitter();
  SurfaceFitter(SurfaceFitter&&) noexcept;
  SurfaceFitter& operator=(SurfaceFitter&&) noexcept;

  /// The mesh the fits live on (the cut mesh with one_sided and features).
  const TriMesh& mesh() const;
  /// Vertex count of the mesh given to the constructor (mesh() may have more: cut copies).
  size_t source_vertices() const;
  const FitOptions& options() const;
  const VertexFit& fit(VertexHandle v) const;
  FitStats stats() const;

  /// Fitted unit normal at a vertex of the reference mesh (§3, from the fit's gradient).
  Vec3 normal(VertexHandle v) const;
  /// Normal used as the fit's frame axis w and for the locate() projection (§1.1: the
  /// area-weighted normal, or the fitted normal of the previous refinement pass).
  Vec3 frame_normal(VertexHandle v) const;
  /// Mean edge length of the reference mesh.
  double mean_edge_length() const;
  /// Normal and curvatures at a vertex of the reference mesh.
  Differential differential(VertexHandle v) const;

  /// WALF point of triangle f at barycentrics bary (§2.2). Interpolates vertices, C0 on edges.
  Vec3 evaluate(FaceHandle f, const Eigen::Vector3d& bary) const;
  /// WALF point on the edge a-b at parameter t (0 -> a, 1 -> b); uses only the two edge fits.
  Vec3 evaluate_edge(VertexHandle a, VertexHandle b, double t) const;

  /// Finds the parent triangle of p searching the 1-ring, then the 2-ring of `near` (§2.3).
  Location locate(VertexHandle near, const Vec3& p) const;
  /// Finds the parent triangle of an arbitrary point near the surface (spatial search).
  Location locate_global(const Vec3& p) const;

  /// Locates p starting from triangle `start` and walking across edges towards it, never
  /// across a boundary of mesh() (with one-sided fits: never across a feature edge or seam,
  /// whose sides are different vertices of the cut mesh), then from the nearest vertex of the
  /// triangle reached as locate() does but without trying the vertex's other copies: p's
  /// location on start's side of a seam.
  Location locate_from(FaceHandle start, const Vec3& p) const;

  /// WALF projection of p, searching from vertex `near` of the reference mesh.
  Vec3 project(VertexHandle near, const Vec3& p) const;
  /// WALF projection of an arbitrary point near the surface.
  Vec3 project_global(const Vec3& p) const;
  /// Flat (linear) projection: the point of the faceted reference mesh at p's location.
  Vec3 project_linear(VertexHandle near, const Vec3& p) const;

  /// Number of locate() calls that needed the clamping fallback since construction.
  int64_t fallback_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace remesh::fitting

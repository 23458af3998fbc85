#pragma once
/// @file reconstruction.h
/// The surface that new and moved points go onto (docs/ALGORITHMS.md §2, §9): one interface
/// for adaptation (edge and face points), optimization and untangling (normals and the
/// projection of moved points) and refinement (the extra nodes of curved elements).
///
/// A reconstruction serves one *domain* mesh, given when it is built (a copy is kept, so the
/// caller may edit its own mesh); vertex and face handles passed to it are the domain mesh's,
/// which agree with the caller's until the caller garbage-collects. It is either built on the
/// domain mesh itself (make_reconstruction: WALF, faceted, Walton–Meek, or no projection) or a
/// fixed reconstruction of another mesh that the domain mesh's points are mapped onto
/// (reference_reconstruction, §2.4: e.g. the WALF of a job's input).

#include <cstdint>
#include <functional>
#include <memory>

#include "core/fitting/surface_fitter.h"
#include "core/fitting/walton.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {

/// The reconstruction methods.
enum class ReconstructionKind {
  walf,    ///< WALF, the high-order blend of the vertex fits (§2)
  linear,  ///< the flat triangles (baseline; curvatures do not converge)
  walton,  ///< Walton–Meek G1 quartic patches (§9.2, walton.h)
  none,    ///< no projection: points stay where they are put (tangential moves only)
};

/// A surface reconstruction for one domain mesh. Queries are const and thread-safe (those of a
/// reference_reconstruction with hints: for distinct vertices at a time).
class Reconstruction {
 public:
  virtual ~Reconstruction() = default;
  virtual ReconstructionKind kind() const = 0;
  /// The domain mesh: the mesh whose handles the queries take (for a reconstruction built
  /// with one-sided fits, the fits' cut mesh, whose first vertices are the input's).
  virtual const TriMesh& mesh() const = 0;

  /// Point on the reconstructed edge a-b at parameter t (0 -> a, 1 -> b); symmetric:
  /// edge_point(a, b, t) == edge_point(b, a, 1 - t) up to the rounding of 1 - t.
  /// @pre a, b adjacent vertices of the domain mesh.
  virtual Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const = 0;
  /// Point of the reconstruction of face f at barycentrics (face vertex order).
  virtual Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const = 0;
  /// Puts p, a point moved from (or near) vertex `near`, onto the reconstruction: locate
  /// (§2.3), then evaluate there. none: p itself.
  virtual Vec3 project(VertexHandle near, const Vec3& p) const = 0;
  /// Unit normal at vertex v, for the tangent plane of a move.
  virtual Vec3 normal(VertexHandle v) const = 0;
  /// Projections that needed the locate fallback (§2.3) in the reconstruction's own fits
  /// since it was built; 0 for Walton–Meek and for a fixed reference (whose fitter is shared).
  virtual int64_t fallback_count() const { return 0; }
};

/// Builds a reconstruction on the mesh as it is (e.g. at the start of a pass or a step).
using ReconstructionFactory = std::function<std::unique_ptr<Reconstruction>(const TriMesh&)>;

/// The reconstruction `kind` of `mesh` (the domain mesh: its own reconstruction).
/// walf: a SurfaceFitter with `fit`; edge points SurfaceFitter::evaluate_edge, face points
///   evaluate, projection project, normals the fitted ones.
/// linear: straight-edge and flat-triangle points; projection project_linear (located with a
///   fit with `fit`), fitted normals.
/// none: as linear for points, projection the identity, fitted normals.
/// walton: WaltonSurface with WaltonNormals::mesh; located, and normals, with a degree-2 fit
///   (`fit` is ignored).
/// @pre `mesh` has no deleted elements (garbage-collected), no non-manifold vertices.
std::unique_ptr<Reconstruction> make_reconstruction(const TriMesh& mesh, ReconstructionKind kind,
                                                    const FitOptions& fit = {});
/// Walton–Meek patches with the given vertex normals (walton.h); located with a degree-2 fit.
std::unique_ptr<Reconstruction> make_walton_reconstruction(const TriMesh& mesh,
                                                           WaltonNormals normals);
/// A factory for make_reconstruction(·, kind, fit).
ReconstructionFactory reconstruction_factory(ReconstructionKind kind, const FitOptions& fit = {});

/// `factory`'s reconstruction of `mesh`, or the WALF of `mesh` with `fit` and `threads` when
/// the factory is empty (the optimize and untangle steps' default).
std::unique_ptr<Reconstruction> reconstruct(const ReconstructionFactory& factory,
                                            const TriMesh& mesh, FitOptions fit, int threads);

/// A factory of reconstructions that map the domain mesh onto a fixed reference (§2.4):
/// points are located on `reference` and evaluated on its WALF (walf) or its flat triangles
/// (linear; none: not projected). Edge and face points: the domain mesh's straight point,
/// located spatially. project(v, p): with `hints`, domain vertex v starts its search at
/// reference vertex v, then at the reference vertex nearest to its last location (spatially
/// when that fails, and for vertices beyond the reference's count); without, every search is
/// spatial. Normals: the reference's fitted normals at the location of the vertex, blended
/// with the barycentrics. walton: @throws InvalidInput (its patches are rebuilt per mesh).
/// copy_domain false: the domain is the caller's mesh itself, not a copy (no copy per
/// iteration: for the optimize and untangle steps, which ask about a vertex before they move
/// it and do not change the connectivity while the reconstruction lives); the mesh must
/// outlive the reconstruction.
ReconstructionFactory reference_reconstruction(std::shared_ptr<const SurfaceFitter> reference,
                                               ReconstructionKind kind, bool hints,
                                               bool copy_domain = true);

}  // namespace remesh::fitting

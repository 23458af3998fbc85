#pragma once
/// @file point_placer.h
/// Where adaptation and smoothing put new and moved points (docs/ALGORITHMS.md §9): WALF
/// (high-order, §2), linear (the flat reference triangles) or Walton–Meek (G1 quartic
/// patches). A placer is built on a *reference* mesh (a copy is kept, so the caller may edit
/// its own mesh); vertex handles passed to it are those of the reference mesh, which agree
/// with the caller's mesh until the caller garbage-collects.

#include <functional>
#include <memory>
#include <string_view>

#include "core/adapt/walton.h"
#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::adapt {

/// The point-placement method (maps 1:1 onto pipeline::Projection walf/linear/walton).
enum class Placement { walf, linear, walton };

/// @throws InvalidInput for anything but "walf", "linear", "walton".
Placement parse_placement(std::string_view s);
std::string_view placement_name(Placement p);

/// Point placement on one reference mesh. Queries are const and thread-safe.
class PointPlacer {
 public:
  virtual ~PointPlacer() = default;
  /// Point on the reconstructed edge a-b at parameter t (0 -> a, 1 -> b); symmetric:
  /// edge_point(a, b, t) == edge_point(b, a, 1 - t) up to the rounding of 1 - t.
  /// @pre a, b adjacent vertices of the reference mesh.
  virtual Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const = 0;
  /// Point of the reconstruction of face f at barycentrics (face vertex order).
  virtual Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const = 0;
  /// Projects p (near vertex `near` of the reference mesh) onto the reconstruction:
  /// locate (§2.3), then face_point.
  virtual Vec3 project(VertexHandle near, const Vec3& p) const = 0;
  /// The fitter used for location and normals (its mesh is the reference mesh; for the
  /// placers of reference_placer_factory, the fixed reference's mesh).
  virtual const fitting::SurfaceFitter& fitter() const = 0;
  virtual Placement placement() const = 0;
};

/// Builds a placer on a reference mesh.
using PointPlacerFactory = std::function<std::unique_ptr<PointPlacer>(const TriMesh&)>;

/// WALF of degree `degree` (edge points: SurfaceFitter::evaluate_edge), linear (straight-edge
/// points, flat-triangle projection; location uses a degree-`degree` fit) or Walton (the
/// mesh's vertex normals, WaltonNormals::mesh; location uses a degree-2 fit; `degree` is
/// ignored). @pre `reference` has no deleted elements (garbage-collected).
std::unique_ptr<PointPlacer> make_placer(const TriMesh& reference, Placement method, int degree);

/// Walton–Meek placement with the given vertex normals (walton.h, WaltonNormals).
std::unique_ptr<PointPlacer> make_walton_placer(const TriMesh& reference, WaltonNormals normals);

/// A factory for make_placer(·, method, degree).
PointPlacerFactory placer_factory(Placement method, int degree);

/// A factory of placers that put points on a fixed reconstruction (docs/ALGORITHMS.md §2.4), e.g.
/// the WALF of a job's input, instead of one built on each mesh: the straight point on the
/// caller's mesh, located spatially on `reference` and evaluated on its WALF (walf) or its
/// flat triangles (linear). Placement::walton: @throws InvalidInput.
PointPlacerFactory reference_placer_factory(std::shared_ptr<const fitting::SurfaceFitter> reference,
                                            Placement method);

}  // namespace remesh::adapt

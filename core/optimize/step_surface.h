#pragma once
/// @file step_surface.h
/// What one vertex-moving step needs from the reference surface (docs/ALGORITHMS.md §2.3-2.4):
/// normals at the old vertices and a projection of moved points. Built from a
/// fitting::SurfaceFitter on the mesh as it was at the start of the step, or left empty for
/// pure tangential moves on planar test meshes.

#include <functional>
#include <memory>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {
class SurfaceFitter;
}

namespace remesh::optimize {

/// How moved vertices are put back on the surface.
enum class ProjectionKind {
  walf,    ///< onto the WALF reconstruction of the old mesh (default, high order)
  linear,  ///< onto the faceted old mesh (baseline; curvatures do not converge)
  none,    ///< no projection: tangential move only
};

struct StepSurface {
  /// Unit normal at old vertex v (thread-safe). Empty: area-weighted face normals.
  std::function<Vec3(VertexHandle)> normal;
  /// Puts the point p (moved from old vertex v) back on the surface (thread-safe).
  /// Empty: identity.
  std::function<Vec3(VertexHandle, const Vec3&)> project;
};

/// A StepSurface together with whatever it refers to (kept alive for the step).
struct OwnedStepSurface {
  StepSurface surface;
  std::shared_ptr<const void> owner;
};
/// Builds the reference of one step on the mesh as it is at the step's start (e.g. a
/// baseline such as Walton–Meek patches). Empty: the step uses its ProjectionKind.
using StepSurfaceFactory = std::function<OwnedStepSurface(const TriMesh&)>;

/// StepSurface over a fitter built on the current mesh (same vertex handles).
/// kind = none keeps the fitted normals but does not project.
/// @pre the fitter outlives the returned object.
StepSurface make_step_surface(const fitting::SurfaceFitter& fitter, ProjectionKind kind);

/// Area-weighted unit vertex normals (sum of unnormalized face normals), §1.1 step 1.
std::vector<Vec3> area_weighted_normals(const TriMesh& mesh);

/// Orthonormal tangents (t1, t2) of a unit normal w, by the rule of §1.2.
void tangent_frame(const Vec3& w, Vec3& t1, Vec3& t2);

}  // namespace remesh::optimize

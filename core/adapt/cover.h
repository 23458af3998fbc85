#pragma once
/// @file cover.h
/// Covering the input [ours]: input vertices the remeshed surface has cut off (a sharp rim
/// the fits round, a tip between output vertices) are taken back by moving the nearest
/// output vertex onto them. With interpolatory fits (the default) an input vertex is a point
/// of the input's reconstruction, so the moved vertex stays on the surface the job keeps.
/// Every move is guarded as the job's other local operations are: no new folded triangle
/// (the fold metric's rule, quality::fold_change), no triangle turned by over 60 deg, no new
/// self-intersection (quality::IntersectionGuard, exact), and no angle of the moved vertex's
/// triangles below `min_angle_deg`.

#include <cstdint>
#include <vector>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::adapt {

struct CoverOptions {
  double radius = 0;         ///< input vertices farther than this from the mesh are taken back
  double min_angle_deg = 0;  ///< no triangle of a moved vertex below this
  int candidates = 8;        ///< nearest movable output vertices tried for each input vertex
  int rounds = 3;            ///< passes over the input vertices still uncovered
  size_t max_points = 256;   ///< uncovered input vertices taken per round
  bool guard_intersections = true;
  /// The input's reconstruction: where the whole move is refused, the vertex may go part of
  /// the way (3/4, then 1/2), projected onto it. Null: whole moves only.
  const fitting::SurfaceFitter* surface = nullptr;
  /// Output vertices that must not move (feature vertices: they slide on their curves), one
  /// flag per vertex, or empty. Boundary vertices never move.
  const std::vector<char>* locked = nullptr;
};

struct CoverResult {
  int64_t uncovered_before = 0;  ///< input vertices beyond the radius at the start (capped)
  int64_t moved = 0;             ///< output vertices moved onto input vertices
  int64_t uncovered_after = 0;   ///< beyond the radius at the end (capped)
};

/// Moves output vertices of `mesh` onto the vertices of `input` (those on a face) that are
/// farther than options.radius from it, where the guards allow. Connectivity is unchanged.
CoverResult cover(TriMesh& mesh, const TriMesh& input, const CoverOptions& options);

}  // namespace remesh::adapt

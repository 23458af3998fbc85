#pragma once
/// @file repair.h
/// Lossless repair of the everyday defects of real mesh files, so that they can be remeshed
/// instead of refused: consistent orientation per connected component (outward for closed
/// components, by signed volume), removal of exactly duplicated and zero-area faces, welding
/// of coincident vertices, splitting of pinched (non-manifold) vertices into one vertex per
/// fan and of non-manifold edges into manifold sheets, dropping of unreferenced vertices.
/// Nothing else is removed: every face with a non-zero area that is not an exact duplicate
/// survives, with its three positions unchanged, so the repaired mesh covers the input.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh {

struct RepairOptions {
  bool weld = true;            ///< merge vertices with exactly equal positions
  bool orient_outward = true;  ///< closed components with negative signed volume are flipped
};

/// What a repair did; every count is 0 for a clean mesh.
struct RepairReport {
  int64_t vertices_welded = 0;           ///< vertices merged into an equal earlier position
  int64_t degenerate_faces_removed = 0;  ///< a repeated vertex (after welding) or zero area
  int64_t duplicate_faces_removed = 0;   ///< the same three vertices as an earlier face
  int64_t faces_reoriented = 0;          ///< faces whose vertex order was reversed
  int64_t components_turned_outward = 0; ///< closed components that enclosed negative volume
  int64_t non_manifold_edges_split = 0;  ///< edges of more than two faces, cut into sheets
  int64_t non_orientable_cuts = 0;       ///< edges cut because no orientation fits both faces
  int64_t pinched_vertices_split = 0;    ///< vertices with several fans
  int64_t vertices_added = 0;            ///< copies made for the extra fans
  int64_t faces_detached = 0;            ///< last resort: a face given its own three vertices
  int64_t unreferenced_vertices_removed = 0;

  /// Total number of actions (the metrics' `repaired`).
  int64_t actions() const;
  /// One line per kind of action, e.g. "repair: 38 pinched vertices split into one vertex
  /// per fan (+38 vertices)".
  std::vector<std::string> describe() const;
  RepairReport& operator+=(const RepairReport& o);
};

/// Repairs a triangle soup in place (indices must be in range; the caller checks them) so
/// that every edge has at most two faces traversing it in opposite directions and every
/// vertex is one fan (also where the sheets of a non-manifold edge meet again around its ends,
/// as a flap does that hangs from an edge of an open sheet).
/// Vertices keep their order where they survive; split copies are appended.
RepairReport repair_soup(std::vector<Vec3>& points, std::vector<std::array<int, 3>>& faces,
                         const RepairOptions& options = {});

/// Builds a TriMesh from a repaired soup with add_face; a face that still cannot be added gets
/// its own copies of its vertices (counted in report.faces_detached; a last resort that a soup
/// from repair_soup does not need: a detached face leaves the fans of its corners open).
TriMesh mesh_from_repaired_soup(const std::vector<Vec3>& points,
                                const std::vector<std::array<int, 3>>& faces,
                                RepairReport& report);

/// Repairs a built mesh (pinched vertices that OpenMesh holds, orientation, duplicates, ...):
/// a no-op, mesh untouched, when nothing needs repair.
RepairReport repair_mesh(TriMesh& mesh, const RepairOptions& options = {});

}  // namespace remesh

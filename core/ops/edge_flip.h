#pragma once
/// @file edge_flip.h
/// Guarded edge flips (docs/ALGORITHMS.md §5, paper §3.1 and §4.2): validity (§5.1), the
/// valence/energy/angle criteria (§5.2) and flip passes (§5.3). Check, then act, then report.
/// Edge e = (a, b) with incident triangles (a, b, c) and (b, a, d); the flip replaces them by
/// (c, d, b) and (d, c, a), orientation preserved.

#include <cstdint>
#include <functional>

#include "core/mesh/tri_mesh.h"

namespace remesh::ops {

/// Which edges may be flipped at all. Boundary and feature edges (core/features/features.h: the
/// edge's status feature bit) are never flipped, whatever the policy.
struct FlipPolicy {
  /// Extra constraint (feature/locked edges); empty = every interior edge may be flipped.
  std::function<bool(EdgeHandle)> may_flip;
  /// Edges whose two triangle normals differ by more than this are feature edges and are
  /// not flipped (§5.1 rule 1) [ours]; 180 (default) disables the test (60 made fandisk worse).
  double feature_angle_deg = 180;
};

enum class FlipCriterion {
  valence,  ///< reduce max - min of the effective valences of a, b, c, d (paper)
  energy,   ///< reduce the isometry energy of the two triangles (paper)
  angle,    ///< reduce the sum of the angles opposite to the edge (Delaunay, paper)
};

/// §5.1: interior edge allowed by the policy, (c, d) not already an edge, val(a), val(b) > 3,
/// no fold (both new triangles agree with the average normal n_bar and are not degenerate)
/// and the quadrilateral a, d, b, c strictly convex in the plane normal to n_bar.
bool is_flip_valid(const TriMesh& mesh, EdgeHandle e, const FlipPolicy& policy = {});

/// A criterion's measure before and after a (hypothetical) flip; lexicographic in
/// (primary, secondary). Lower is better.
struct FlipMeasure {
  double before = 0, after = 0;
  double before2 = 0, after2 = 0;  ///< tie-break (valence: sum of (valence - 6)^4)
};

/// Measure of the criterion for edge e (does not check validity).
/// valence: primary = max - min of v~ = val + (6 - ideal) over {a, b, c, d} (ideal 6 inside,
///          4 on the boundary); secondary = sum of (v~ - 6)^2 [ours: breaks ties such as the
///          edges of a high-valence pole, where max - min cannot decrease by one flip].
/// energy:  E(a,b,c) + E(b,a,d) before, E(c,d,b) + E(d,c,a) after.
/// angle:   alpha_c + alpha_d before, alpha_a' + alpha_b' after (3-D angles).
FlipMeasure flip_measure(const TriMesh& mesh, EdgeHandle e, FlipCriterion criterion);

/// True if flipping e strictly improves the criterion (margin 1e-12 for energy and angle).
bool flip_improves(const TriMesh& mesh, EdgeHandle e, FlipCriterion criterion);

/// Flips e if it is valid and improves the criterion, and undoes the flip if it raised the
/// number of folded faces (quality::folded_faces: a face against its neighbours' normals)
/// among the faces around the quad [ours: rule 4 alone let flips at creases and seams fold
/// the teapot]. @return whether it flipped.
bool try_flip(TriMesh& mesh, EdgeHandle e, FlipCriterion criterion, const FlipPolicy& policy = {});

struct FlipPassOptions {
  FlipCriterion criterion = FlipCriterion::energy;
  int max_passes = 50;  ///< safety cap on the number of passes over the edge queue
  FlipPolicy policy;
  /// Refuse a flip whose new triangles intersect another face (quality::IntersectionGuard,
  /// exact) [ours].
  bool guard_intersections = true;
};

struct FlipPassResult {
  int64_t flips = 0;
  int passes = 0;
  bool capped = false;  ///< stopped by max_passes with flips still happening
};

/// §5.3: repeatedly tries every edge of a queue (initially all edges); a flip queues the four
/// outer edges of its quadrilateral for the next pass; stops when a pass flips nothing.
/// @pre triangle mesh without deleted elements (flips delete nothing).
FlipPassResult flip_pass(TriMesh& mesh, const FlipPassOptions& options);

}  // namespace remesh::ops

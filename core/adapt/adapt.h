#pragma once
/// @file adapt.h
/// Mesh adaptation by edge split and edge contraction (docs/ALGORITHMS.md §6; paper §3.3,
/// criteria of Jiao et al. [9]). Every new or merged point is placed on a
/// fitting::Reconstruction built on the mesh as it was at the start of the pass (WALF by
/// default; or a fixed reference's, §2.4), so adaptation keeps the geometry to the
/// reconstruction's order of accuracy. The passes themselves are in detail/passes.h.

#include <cstdint>
#include <functional>
#include <utility>
#include <vector>

#include "core/fitting/reconstruction.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::adapt {

/// Parameters; every length/angle left at 0 takes its §6.2 default relative to h.
struct AdaptOptions {
  double h = 0;                 ///< target edge length (required, > 0)
  int degree = 2;               ///< fitting degree of the default WALF (when no factory is given)
  int max_rounds = 10;          ///< split + contract rounds (stops early without change)
  double long_abs = 0;          ///< L: absolute longness (default 1.5 h)
  double long_min_short = 0;    ///< s: min shortest edge for relative longness (0.267 h)
  double large_angle_deg = 145; ///< theta_l: large opposite angle (relative longness)
  double small_angle_deg = 15;  ///< theta_s: small opposite angle (absolute small angle)
  double rel_short = 0.25;      ///< r: relative shortness fraction
  double rel_small = 0.45;      ///< R: relative small-triangle fraction
  double small_abs = 0;         ///< S: absolute small-triangle threshold (default R h)
  /// Absolute shortness [ours]: also contract edges shorter than this (0 = off, the paper's
  /// criteria only). The paper's four criteria remove poor triangles but do not coarsen a
  /// good mesh towards a larger h; this one does (the pipeline sets 0.7 h: the halves of a
  /// split edge, > 0.75 h, do not qualify).
  double short_abs = 0;
  double normal_cos = 0.8660254037844386;  ///< min n_new . n_old for contraction (cos 30)
  bool split = true;            ///< run the split pass
  bool contract = true;         ///< run the contraction pass
  /// Vertices that must not move (never removed; a contraction onto them keeps their
  /// position). Boundary vertices are always treated as fixed. Called with handles of the
  /// current mesh, which garbage collection renumbers: base it on a vertex property.
  std::function<bool(VertexHandle)> is_fixed;
  /// Stop after the round in which the mesh exceeds this many vertices (0 = no cap): a
  /// placement that diverges (coarse input, sharp "folds") makes every round split again.
  int64_t max_vertices = 0;
  /// Also contract boundary edges that the criteria select [ours]: the merged vertex keeps the
  /// position of the endpoint where the boundary turns more (a corner stays a corner), so the
  /// boundary stays on the input's polyline; and split boundary edges at their midpoint on the
  /// boundary curve (cubic through four boundary vertices, one-sided at corners) instead of
  /// the reconstruction's edge point. Off: boundary edges are never contracted and are split
  /// with the reconstruction.
  bool contract_boundary = false;
  /// Guard every split and contraction [ours]: one whose new triangles would add a folded
  /// triangle (quality::fold_change, the fold metric's rule, in its neighbourhood) or
  /// intersect another face (quality::IntersectionGuard, exact), or a split whose new
  /// triangles turn by over 60 deg from the triangle they replace, is skipped; the pass goes
  /// on elsewhere.
  bool guarded = false;
  /// Places left as they are [ours]: no edge with an end where frozen(x) holds is split or
  /// contracted (the pipeline's redo of a pass that folded, around its folds). Empty: none.
  /// Called from several threads at once (the passes choose their edges in parallel).
  std::function<bool(const Vec3&)> frozen;
  /// Local target edge length at a point (error-driven sizing, sizing.h); empty: h everywhere.
  /// Every length threshold of an edge is scaled by sizing(midpoint) / h. Called from several
  /// threads at once, as frozen.
  std::function<double(const Vec3&)> sizing;
};

/// Thresholds of §6.2 resolved from AdaptOptions (all absolute).
struct AdaptThresholds {
  double l, L, s, theta_l, theta_s, r, R, S, normal_cos;
  double short_abs = 0;  ///< absolute shortness (0 = off)
  bool boundary = false; ///< AdaptOptions::contract_boundary
  bool guarded = true;   ///< AdaptOptions::guarded
  /// AdaptOptions::sizing (points into the options, which must outlive the thresholds), or null.
  const std::function<double(const Vec3&)>* sizing = nullptr;
  /// AdaptOptions::frozen (as sizing), or null.
  const std::function<bool(const Vec3&)>* frozen = nullptr;
};
/// The thresholds with every length scaled by s (local sizing).
AdaptThresholds scaled(const AdaptThresholds& t, double s);
/// @throws InvalidInput if h is not finite and positive.
AdaptThresholds resolve_thresholds(const AdaptOptions& options);

struct AdaptResult {
  int64_t n_splits = 0;
  int64_t n_collapses = 0;
  int64_t n_rejected = 0;  ///< contraction candidates rejected by the validity checks
  int rounds = 0;          ///< rounds run
  bool converged = false;  ///< the last round changed nothing
};

/// Splits and contracts edges of `mesh` towards the target length (§6.3): per round, a split
/// pass (decreasing length) then a contraction pass (increasing length), each with a
/// reconstruction built on the current mesh. The mesh is garbage-collected at the end of each
/// pass (vertex and face handles are not preserved across the call).
/// @param factory builds the reconstruction of each pass (on the mesh at its start); empty =>
///        the WALF of degree options.degree (fitting::reconstruction_factory).
/// @pre closed or bordered 2-manifold triangle mesh.
/// @throws InvalidInput for bad options.
AdaptResult adapt(TriMesh& mesh, const AdaptOptions& options,
                  const fitting::ReconstructionFactory& factory = {});

/// Splits the given edges (longest first, at most one split per face), feature and boundary
/// edges at their curve's midpoint (features.h), the others at the reconstruction's edge
/// point (its domain: `mesh`). @return number of splits.
int64_t split_edges(TriMesh& mesh, std::vector<EdgeHandle> edges,
                    const fitting::Reconstruction& surface);

/// Link condition of §6.4: link(a) ∩ link(b) = {c, d} for the edge of halfedge h (for a
/// boundary edge: the single opposite vertex). False means the contraction changes topology.
bool link_condition(const TriMesh& mesh, HalfedgeHandle h);

}  // namespace remesh::adapt

#pragma once
/// @file features.h
/// The feature model [ours]: sharp creases, explicit feature polylines and open boundaries are
/// feature edges; corners are feature vertices that never move. The model lives in the mesh's
/// own status bits, so it survives copies, flips, splits and garbage collection:
///   - an interior edge is a feature edge when its status feature bit is set; every boundary
///     edge is a feature edge;
///   - a vertex is a corner when its status feature bit is set.
/// Every stage reads the bits (fits never reach across a feature edge, flips never flip one,
/// feature vertices move only along their curve, corners never move); the stages that change
/// the connectivity keep them up to date (split_feature_edge, FeatureEdgeMemo).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::features {

struct FeatureOptions {
  /// Interior edges whose two face normals differ by more than this are creases; 0 = none
  /// detected (only explicit and boundary features). 60 deg by default: fandisk's creases are
  /// 700 edges from 35 to 60 deg alike (703 above 50, 700 above 60), while smooth organic
  /// meshes have few edges above it (spot: 10 of 8784; at 40 deg, 73). Edges that touch
  /// a folded triangle (quality::folded_faces) are never detected: untangling is to fix those.
  double feature_angle_deg = 60;
  /// Hysteresis: a detected crease goes on from its ends along edges whose dihedral angle
  /// stays above this (the smaller of it and feature_angle_deg; 0 = off), turning by at most
  /// 45 degrees, until it meets another feature. 35 deg: fandisk's creases fade to 40 deg at
  /// their ends (716 edges above 35 deg, 700 above 60), its smooth parts stay under 30.
  double continue_angle_deg = 35;
  /// A feature vertex whose two feature edges turn by more than this is a corner.
  double corner_angle_deg = 20;
  /// Tips: a vertex on no feature edge whose angle defect (2 pi minus its angles), summed over
  /// the vertices within half the mesh's mean edge of it (at most 6: a dense pole is not a
  /// tip), is over this many degrees is a corner; of such vertices within a mean edge of each
  /// other, the one of the largest sum. 0 = none (the default). A kept tip bounds the angles
  /// around it: its triangles share the 360 deg minus the defect, so a 270 deg tip of
  /// valence 3 has angles of 30 deg at most.
  double tip_defect_deg = 0;
  /// Connected pieces of detected creases (touching no explicit feature) with fewer edges than
  /// this, or that kink (turn by more than corner_angle_deg) at more than
  /// max_kink_fraction of their vertices, are noise and are not kept: scans' sharp edges are
  /// short and zigzag, creases are not.
  int min_detected_chain = 10;
  double max_kink_fraction = 0.25;
  /// Explicit feature edges (vertex index pairs of the mesh), e.g. OBJ `l` polylines.
  std::vector<std::pair<int, int>> edges;
};

struct FeatureReport {
  int64_t crease_edges = 0;    ///< detected by the angle
  int64_t explicit_edges = 0;  ///< given by the user (that are not boundary edges)
  int64_t boundary_edges = 0;
  int64_t corners = 0;         ///< tips included
  int64_t tips = 0;            ///< corners on no feature edge (tip_defect_deg)
  int64_t dropped_short = 0;   ///< detected edges dropped as noise (short or zigzag pieces)
  int64_t feature_edges() const { return crease_edges + explicit_edges + boundary_edges; }
  std::string describe() const;
};

/// Clears and sets the feature bits of `mesh`. @throws InvalidInput for an explicit pair that
/// is not an edge of the mesh (names the pair), or a negative angle.
FeatureReport mark_features(TriMesh& mesh, const FeatureOptions& options);
/// Clears every feature bit (edges and vertices).
void clear_features(TriMesh& mesh);

inline bool is_feature(const TriMesh& m, EdgeHandle e) {
  return m.is_boundary(e) || m.status(e).feature();
}
inline bool is_feature(const TriMesh& m, HalfedgeHandle h) { return is_feature(m, m.edge_handle(h)); }
inline bool is_corner(const TriMesh& m, VertexHandle v) { return m.status(v).feature(); }

/// Number of feature edges at v.
int feature_degree(const TriMesh& m, VertexHandle v);
/// On a feature edge, or a corner (a tip is a corner on no feature edge).
inline bool on_feature(const TriMesh& m, VertexHandle v) {
  return is_corner(m, v) || feature_degree(m, v) > 0;
}
/// A feature vertex that a contraction along its curve never removes (adaptation, §6.3): a
/// curve end or junction (not two feature edges) or, on an interior curve, a corner (boundary
/// corners may go: scans' holes are jagged).
inline bool stays_on_curve(const TriMesh& m, VertexHandle v, bool boundary_curve) {
  return feature_degree(m, v) != 2 || (!boundary_curve && is_corner(m, v));
}
/// A vertex that may move along its curve: on a feature, not a corner, exactly two feature
/// edges; `prev`/`next` receive the other ends of those edges.
bool curve_neighbours(const TriMesh& m, VertexHandle v, VertexHandle& prev, VertexHandle& next);
/// Feature edges of the mesh (boundary included).
int64_t count_feature_edges(const TriMesh& m);
/// Whether any interior edge carries a feature bit.
bool has_interior_features(const TriMesh& m);
/// A tip: a corner on no feature edge (FeatureOptions::tip_defect_deg).
inline bool is_tip(const TriMesh& m, VertexHandle v) {
  return is_corner(m, v) && feature_degree(m, v) == 0;
}
/// Whether any vertex is a tip.
bool has_tips(const TriMesh& m);
/// The vertices that smoothing and untangling keep in place, a flag per vertex (empty when
/// none): every vertex on a feature (on_feature, the boundary included) when the mesh has
/// interior features; else its tips alone (the rule shared by optimize and untangle).
std::vector<char> locked_vertices(const TriMesh& m);

/// A copy of `mesh` cut open along its interior feature edges: a vertex on features gets one
/// copy per fan sector between feature edges, so that each side of a crease is a separate
/// sheet. Faces keep their indices and order; each original vertex keeps its index for its
/// first sector, further copies are appended. `source` (optional) receives the original index
/// of every vertex of the copy. @pre no deleted elements.
TriMesh cut_along_features(const TriMesh& mesh, std::vector<int>* source = nullptr);

/// Remembers the feature edges around an edge about to be collapsed (as vertex pairs) and
/// restores their bits afterwards: OpenMesh merges two edges of each removed triangle and may
/// keep the one without the bit.
class FeatureEdgeMemo {
 public:
  /// Before collapsing halfedge h (from_vertex into to_vertex).
  FeatureEdgeMemo(const TriMesh& m, HalfedgeHandle h);
  /// After the collapse.
  void restore(TriMesh& m) const;

 private:
  VertexHandle removed_, kept_;
  std::vector<std::pair<VertexHandle, VertexHandle>> pairs_;
};

/// Splits edge e at p and keeps the model: when e was a feature edge, both halves are.
/// @return the new vertex.
VertexHandle split_feature_edge(TriMesh& m, EdgeHandle e, const Vec3& p);

}  // namespace remesh::features

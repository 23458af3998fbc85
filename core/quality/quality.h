#pragma once
/// @file quality.h
/// Mesh quality measures (docs/ARCHITECTURE.md §4), all linear in mesh size.

#include <array>
#include <cstdint>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::quality {

/// Isometry energy of one triangle, E = (1/sqrt 3) (|e12|^2+|e23|^2+|e31|^2) / A with A twice
/// the area (docs/ALGORITHMS.md §4.1); 2 for equilateral, +inf for degenerate triangles.
double triangle_energy(const Vec3& a, const Vec3& b, const Vec3& c);

/// Per-face folded flags (docs/ALGORITHMS.md §7.1): n_t . nbar_t < 0, nbar_t the normalized
/// area-weighted average normal of the faces sharing a vertex with t (t excluded). The same
/// for every thread count (0 = the default, resolve_threads), as is every measure below.
std::vector<bool> folded_faces(const TriMesh& mesh, int threads = 0);
int64_t count_folded(const TriMesh& mesh, int threads = 0);

struct QualityReport {
  int64_t vertices = 0, faces = 0, edges = 0;
  double min_angle_deg = 0, max_angle_deg = 0;
  std::array<int64_t, 18> angle_histogram{};  ///< counts of angles in [10k, 10k+10) degrees
  int valence_min = 0, valence_max = 0;       ///< over interior vertices
  int64_t folded = 0;
  double energy = 0;                          ///< total isometry energy
  double edge_min = 0, edge_max = 0, edge_mean = 0;
};
/// @pre triangle mesh without deleted elements
QualityReport quality_report(const TriMesh& mesh, int threads = 0);

/// Smallest interior angle of the mesh, in radians.
double min_angle(const TriMesh& mesh, int threads = 0);
/// Smallest interior angle of face f at the mesh's positions, in radians.
double face_min_angle(const TriMesh& mesh, FaceHandle f);
double mean_edge_length(const TriMesh& mesh);

}  // namespace remesh::quality

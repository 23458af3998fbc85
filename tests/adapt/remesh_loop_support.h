#pragma once
/// @file remesh_loop_support.h
/// TEST SUPPORT ONLY: the Table 1 protocol loop of docs/ALGORITHMS.md §10.6 (adapt + flips +
/// tangential smoothing, every point placed on the method's reconstruction). It is the paper's
/// comparison protocol, not the product's loop: the adaptation tests of the product run the
/// pipeline's adapt stage (adapt_support.h). Not part of the library.

#include "core/adapt/adapt.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::test_support {

struct LoopOptions {
  double h = 0;                                    ///< target edge length
  int degree = 2;                                  ///< WALF degree (walf reconstruction)
  fitting::ReconstructionKind reconstruction = fitting::ReconstructionKind::walf;
  int iterations = 5;                              ///< outer iterations
  int smooth_steps = 2;                            ///< smoothing steps per iteration
  double short_abs_rel = 0;  ///< AdaptOptions::short_abs as a fraction of h (0 = off)
  /// Builds every pass's reconstruction; empty => fitting::reconstruction_factory of
  /// `reconstruction` with a degree-`degree` fit (degree 2 for linear: it only locates).
  fitting::ReconstructionFactory factory;
};

/// Flips interior edges by the Delaunay (angle) criterion with the §5.1 validity checks.
int delaunay_flips(TriMesh& mesh);
/// Flips that reduce the squared deviation of valences from 6 (§5.1 validity).
int valence_flips(TriMesh& mesh);
/// One Jacobi step of tangential area-weighted centroid smoothing; moved points are
/// projected onto `surface` (built on the mesh before the step; its normals give the tangent
/// planes); moves that would flip a triangle are halved, then dropped.
/// @return number of vertices moved.
int smooth_step(TriMesh& mesh, const fitting::Reconstruction& surface);
/// iterations x (adapt, valence flips, smoothing with a fresh reconstruction, Delaunay flips).
void remesh_loop(TriMesh& mesh, const LoopOptions& options);

}  // namespace remesh::test_support

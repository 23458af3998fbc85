#pragma once
/// @file laplace_beltrami.h
/// Generalized-finite-difference (GFD) Laplace-Beltrami operator built from the local WLS
/// height fits (docs/ALGORITHMS.md §11.2): at every vertex i the nodal function phi is fitted over
/// the same stencil, weights and basis as the geometric fit (degree = the geometric fit's
/// deg_out, no oscillation safeguard, so the map is linear), and
///   Delta phi = g^{ij} phi_ij - (g^{ij} f_ij)(grad f . grad phi)/l^2
/// with g = I + grad f grad f^T of the geometric height function f. Row i of the sparse
/// matrix L holds the coefficients of phi_j (stencil) and phi_i (diagonal, minus their sum).
/// Applied to the coordinate functions, L x = M n (M = k1 + k2, negative on convex parts).

#include <cstdint>

#include <Eigen/Sparse>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::evolve {

/// Row-major sparse operator (one row per vertex, columns = vertex indices).
using SparseOperator = Eigen::SparseMatrix<double, Eigen::RowMajor>;

struct LaplaceBeltramiOptions {
  /// Apply the Christoffel term -(g^{ij} f_ij)(grad f . grad phi)/l^2 and use g^{-1}
  /// (true, §11.2); false = plain phi_uu + phi_vv in the fitted frame (for comparisons).
  bool graph_correction = true;
  int threads = 0;  ///< 0 = the fitter's thread count (FitOptions.threads)
};

struct LaplaceBeltramiStats {
  int64_t rows = 0;
  int64_t fallback_rows = 0;  ///< vertices whose fit had degree < 2: cotangent row instead
  int64_t nonzeros = 0;
  int min_degree = 0;         ///< smallest operator degree over the GFD rows
};

struct LaplaceBeltramiResult {
  SparseOperator L;
  LaplaceBeltramiStats stats;
};

/// One GFD row from raw local data (the building block; exposed for tests).
/// Points (u_k, v_k) with weights w_k in the frame of the vertex (centre excluded), the
/// operator degree and the geometric fit's first and second derivatives at the origin.
/// @param interpolatory fit without constant term (true) or with a centre row of weight
///        `centre_weight` (approximating fits).
/// @param out coefficients alpha_k of (phi_k - phi_i), m entries: Delta phi = sum_k alpha_k
///        (phi_k - phi_i).
/// @return the degree actually used (< 2 means the row could not be built; out is zeroed).
int gfd_laplace_row(const double* u, const double* v, const double* w, int m, int degree,
                    bool interpolatory, double centre_weight, const double geom[5],
                    bool graph_correction, double* out);

/// Builds L on the fitter's reference mesh (indices = the fitter mesh's vertex indices),
/// reusing its fits, frames and stencil rings. Vertices whose fit degree is < 2 (too few
/// points, rank loss) get a cotangent-Laplacian row (counted in stats.fallback_rows).
/// @pre fitter.options().degree >= 2 for a high-order operator (degree 1 gives cotangent
///      rows everywhere).
LaplaceBeltramiResult laplace_beltrami(const fitting::SurfaceFitter& fitter,
                                       const LaplaceBeltramiOptions& options = {});

/// Convenience: fits `mesh` with `fit` and builds L.
LaplaceBeltramiResult laplace_beltrami(const TriMesh& mesh, const fitting::FitOptions& fit,
                                       const LaplaceBeltramiOptions& options = {});

/// Cotangent Laplacian (barycentric area lumping) of a triangle mesh: (1/A_i) sum_j
/// (cot a_ij + cot b_ij)/2 (x_j - x_i), A_i a third of the incident triangle areas.
/// Baseline for comparisons and the fallback rows.
SparseOperator cotangent_laplacian(const TriMesh& mesh);

}  // namespace remesh::evolve

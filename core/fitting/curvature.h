#pragma once
/// @file curvature.h
/// Normals and curvatures of a height function f(u, v) over a local frame from its first and
/// second derivatives at the origin (docs/ALGORITHMS.md §3).
/// Sign convention: curvatures are measured w.r.t. the normal (-f_u, -f_v, 1)/l, i.e. the
/// frame's w side; with outward frames convex regions have H < 0 (H = -1/r on a sphere of
/// radius r); K does not depend on orientation; H = (k1 + k2)/2.

#include "core/mesh/tri_mesh.h"

namespace remesh::fitting {

/// Derivatives of the height function at the origin of the frame.
struct HeightDerivatives {
  double fu = 0, fv = 0, fuu = 0, fuv = 0, fvv = 0;
};

/// Curvatures in frame coordinates.
struct LocalCurvature {
  Eigen::Vector3d normal;        ///< unit normal in (u, v, w) coordinates
  double H = 0, K = 0;           ///< mean (average) and Gaussian curvature
  double k1 = 0, k2 = 0;         ///< principal curvatures, k1 >= k2
  Eigen::Vector3d d1, d2;        ///< unit principal directions in (u, v, w) coordinates
};

/// §3 formulas: n = (-a,-b,1)/l, K = (f_uu f_vv - f_uv^2)/l^4,
/// H = ((1+b^2) f_uu - 2ab f_uv + (1+a^2) f_vv)/(2 l^3), k1,2 = H +- sqrt(max(H^2-K, 0)),
/// directions = eigenvectors of I^-1 II mapped by [t_u, t_v] = [(1,0,a), (0,1,b)].
/// d2 = n x d1; for umbilic points d1 is the projection of the u axis.
LocalCurvature curvature_from_derivatives(const HeightDerivatives& g);

/// The same mapped to global coordinates with the frame (t1, t2, w).
struct GlobalCurvature {
  Vec3 normal, d1, d2;
  double H = 0, K = 0, k1 = 0, k2 = 0;
};
GlobalCurvature curvature_in_frame(const HeightDerivatives& g, const Vec3& t1, const Vec3& t2,
                                   const Vec3& w);

}  // namespace remesh::fitting

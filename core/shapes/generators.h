#pragma once
/// @file generators.h
/// Test-shape generators (docs/ALGORITHMS.md §10.4): all produce closed, outward-oriented
/// 2-manifold meshes with vertices exactly on the surface (closest-point projected).

#include <cstdint>

#include "core/mesh/tri_mesh.h"
#include "core/shapes/implicit_surface.h"

namespace remesh::shapes {

/// Lat-long mesh of a star-shaped surface (sphere, ellipsoid, harmonic): theta_i = i pi/n_theta,
/// i = 1..n_theta-1, phi_j = 2 pi j/n_phi, plus both poles; points where the ray in direction
/// (theta, phi) meets the surface. 40x40 gives 1562 vertices / 3120 triangles.
TriMesh latlong_mesh(const ImplicitSurface& surface, int n_theta, int n_phi);

/// Icosphere of radius r: the icosahedron subdivided `level` times (4^level x 20 faces),
/// vertices projected to the sphere.
TriMesh icosphere(int level, double radius = 1.0);

/// Marching-tetrahedra mesh of the surface on a grid of spacing g (origin shifted by 0.1234 g),
/// welded, zero-area triangles dropped, oriented outward, vertices replaced by closest points.
/// Each grid edge gives at most one vertex, so the result is a closed 2-manifold; triangles near
/// grid nodes where F is almost 0 can be tiny (areas ~1e-12 g^2) but are never degenerate.
/// @pre spacing well below the smallest feature (e.g. < r/2 for a torus): a coarser grid can
///      resolve a different topology. @throws InvalidInput for spacing <= 0,
///      LimitExceeded for grids above 4e8 nodes, SolverError if the result is not closed.
TriMesh marching_mesh(const ImplicitSurface& surface, double spacing);

/// Moves every vertex by amplitude * U(0,1) * (random unit vector), then back onto the surface
/// with closest_point (fixed seed => reproducible). Used to make folded meshes.
void perturb(TriMesh& mesh, const ImplicitSurface& surface, double amplitude, uint32_t seed);

}  // namespace remesh::shapes

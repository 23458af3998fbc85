#pragma once
/// @file vertex_normals.h
/// Area-weighted vertex normals (docs/ALGORITHMS.md §1.1 step 1): the normals the WLS fits
/// start their frames from.

#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh::geometry {

/// Unit vertex normals n_v = N_v / |N_v|, N_v the sum of the unnormalized normals
/// (x1 - x0) x (x2 - x0) of v's faces (weights: twice the areas). Where N_v is zero or not
/// finite (a fan of degenerate or cancelling faces), the sum of the faces' unit normals is
/// used instead; where that is zero too (or v has no face), (0, 0, 1).
/// @return one normal per vertex handle index (deleted faces do not count).
std::vector<Vec3> area_weighted_normals(const TriMesh& mesh);

}  // namespace remesh::geometry

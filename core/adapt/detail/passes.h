#pragma once
/// @file passes.h
/// The single passes of adapt() (docs/ALGORITHMS.md §6.3-6.4), for tests and custom loops;
/// not part of the adapt module's interface (adapt.h), which runs them in rounds.

#include <cstdint>
#include <functional>
#include <utility>

#include "core/adapt/adapt.h"
#include "core/fitting/reconstruction.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::adapt::detail {

/// One split pass: the edges the §6.2 criteria select, longest first, at the reconstruction's
/// edge point (its domain: `mesh`). @return number of splits.
int64_t split_pass(TriMesh& mesh, const AdaptThresholds& t, const fitting::Reconstruction& surface);
/// One contraction pass, merged points on the reconstruction. @return (collapses, rejected
/// candidates).
std::pair<int64_t, int64_t> contract_pass(TriMesh& mesh, const AdaptThresholds& t,
                                          const fitting::Reconstruction& surface,
                                          const std::function<bool(VertexHandle)>& is_fixed = {});

/// All contraction checks of §6.4 for moving from_vertex(h) into to_vertex(h) and placing the
/// merged vertex at p: OpenMesh is_collapse_ok, link condition, valence(c, d) > 3, > 4
/// vertices left, interior edge (or, with t.boundary, a boundary edge whose face's third
/// vertex keeps valence > 2 and whose loop keeps more than 3 edges), surviving triangles keep
/// n_new . n_old >= normal_cos and twice-area > 1e-12 l^2, no new edge longer than L.
bool collapse_valid(const TriMesh& mesh, HalfedgeHandle h, const Vec3& p, const AdaptThresholds& t);

}  // namespace remesh::adapt::detail

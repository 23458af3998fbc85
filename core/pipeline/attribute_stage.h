#pragma once
/// @file attribute_stage.h
/// Internal to the pipeline: the input's attributes (core/mesh/attributes.h) are taken off the
/// mesh before the stages, which work on positions, and put on the output at the end
/// (docs/ALGORITHMS.md §2.5): per-vertex fields by FieldTransfer; corner UVs by FieldTransfer
/// on the sheets of the input's one-sided reconstruction (UV seams and group borders are
/// feature edges, so the reconstruction is cut along them: a vertex on a seam gets, in each
/// output face, the values of that face's side); face groups from the input face under each
/// output face's centroid; the material library as it was.

#include <array>
#include <memory>
#include <utility>
#include <vector>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/attributes.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::pipeline {

struct InputAttributes {
  VertexFields fields;
  std::vector<std::array<Eigen::Vector2d, 3>> corner_uvs;  ///< per input face, fv order
  std::vector<int> groups;                                 ///< per input face
  std::shared_ptr<const MaterialLibrary> library;
  bool empty() const {
    return fields.empty() && corner_uvs.empty() && groups.empty() && !library;
  }
};

/// Takes every attribute off `mesh` (kept in the result when `keep`, else dropped).
InputAttributes take_attributes(TriMesh& mesh, bool keep);
/// After a repair of `mesh` that renumbered vertices or faces: the attributes of `before`
/// (the mesh as it was) moved onto `mesh` by position (vertices) and by their three corner
/// positions (faces; a face repair made that no input face had gets no group and zero UVs).
void remap_after_repair(InputAttributes& a, const TriMesh& before, const TriMesh& mesh);
/// UV seams and group borders of `mesh` with these attributes, as vertex index pairs: the
/// job's extra explicit feature edges.
std::vector<std::pair<int, int>> attribute_feature_edges(const TriMesh& mesh,
                                                         const InputAttributes& a);
/// Puts the attributes on `output`, from `input` (the WALF of the input mesh, one-sided).
void put_attributes(TriMesh& output, const InputAttributes& a,
                    const fitting::SurfaceFitter& input, int threads);

}  // namespace remesh::pipeline

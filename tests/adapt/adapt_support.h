#pragma once
/// @file adapt_support.h
/// Helpers of the adaptation tests: the pipeline's adapt stage (adapt interleaved with
/// flips and optimization, docs/ALGORITHMS.md §0), exactly as `remesh-client run --adapt` runs it.

#include <string>

#include "core/io/mesh_io.h"
#include "core/mesh/tri_mesh.h"
#include "core/pipeline/pipeline.h"

namespace remesh::test_support {

/// `iterations` outer iterations of adapt + flips + optimization towards edge length h with
/// the given projection (run_pipeline with adapt = true).
inline void pipeline_adapt(TriMesh& mesh, double h, int degree, pipeline::Projection projection,
                           int iterations) {
  pipeline::JobOptions o;
  o.adapt = true;
  o.target_edge = h;
  o.degree = degree;
  o.projection = projection;
  o.optimize_iterations = iterations;
  mesh = pipeline::run_pipeline(std::move(mesh), o).mesh;
}

/// Euler characteristic V - E + F (deleted elements skipped).
inline int euler_characteristic(const TriMesh& mesh) {
  int v = 0, e = 0, f = 0;
  for (auto x : mesh.vertices()) v += !mesh.status(x).deleted();
  for (auto x : mesh.edges()) e += !mesh.status(x).deleted();
  for (auto x : mesh.faces()) f += !mesh.status(x).deleted();
  return v - e + f;
}

/// A shared real mesh, read with the library's OBJ reader.
inline TriMesh read_real_mesh(const std::string& name) {
  return io::read_mesh_file(std::string(REMESH_REAL_DATA) + "/" + name);
}

}  // namespace remesh::test_support

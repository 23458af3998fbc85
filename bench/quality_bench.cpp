// Self-intersection and distance costs (core/quality): SelfIntersectionIndex construction and
// its pairs, and MeshDistance construction (radius: the mean edge), on THREADS threads
// (default 1); IntersectionGuard construction over every face, and the queries of a flip pass
// (the two triangles of every edge's flip against the mesh),
// on a lat-long sphere of about 100k vertices (valence-448 poles, where every face of a cell
// shares the pole) and on the vendored stanford-bunny. A plain program that prints figures
// (run: build/bin/quality_bench [ROUNDS [THREADS]], the best of 5 rounds by default); the query count is printed so that two
// builds can be compared on the same work.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/mesh/tri_mesh.h"
#include "core/quality/intersection_guard.h"
#include "core/quality/mesh_distance.h"
#include "core/quality/quality.h"
#include "core/quality/self_intersection.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "core/util/allocator.h"
#include "core/util/parallel.h"

namespace {

using remesh::FaceHandle;
using remesh::TriMesh;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The flip of every interior edge: its two new triangles, replacing the edge's two faces.
int64_t flip_queries(const TriMesh& mesh, const remesh::quality::IntersectionGuard& guard) {
  int64_t refused = 0;
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    const auto a = mesh.to_vertex_handle(h0), b = mesh.to_vertex_handle(h1);
    const auto c = mesh.to_vertex_handle(mesh.next_halfedge_handle(h0));
    const auto d = mesh.to_vertex_handle(mesh.next_halfedge_handle(h1));
    remesh::quality::TriangleRef t[2];
    t[0].vertices = {c.idx(), d.idx(), a.idx()};
    t[1].vertices = {d.idx(), c.idx(), b.idx()};
    for (auto& tri : t)
      for (int k = 0; k < 3; ++k) tri.points[static_cast<size_t>(k)] = mesh.point(remesh::VertexHandle(tri.vertices[static_cast<size_t>(k)]));
    const FaceHandle replaced[2] = {mesh.face_handle(h0), mesh.face_handle(h1)};
    refused += guard.adds_intersections(t, replaced);
  }
  return refused;
}

void measure(const char* name, const TriMesh& mesh, int rounds, int threads) {
  const remesh::DefaultThreads scope(threads);
  double build = 1e300, query = 1e300, index = 1e300, join = 1e300, distance = 1e300;
  const double h = remesh::quality::mean_edge_length(mesh);
  int64_t refused = 0, pairs = 0;
  for (int r = 0; r < rounds; ++r) {
    auto t0 = Clock::now();
    const remesh::quality::SelfIntersectionIndex si(mesh);
    index = std::min(index, seconds_since(t0));
    t0 = Clock::now();
    pairs = static_cast<int64_t>(si.pairs(threads).size());
    join = std::min(join, seconds_since(t0));
    t0 = Clock::now();
    const remesh::quality::MeshDistance within_h(mesh, h);
    distance = std::min(distance, seconds_since(t0));
    t0 = Clock::now();
    const remesh::quality::IntersectionGuard guard(mesh);
    build = std::min(build, seconds_since(t0));
    t0 = Clock::now();
    refused = flip_queries(mesh, guard);
    query = std::min(query, seconds_since(t0));
  }
  std::printf("%-16s %8zu faces  index %7.2f ms, pairs %7.2f ms (%lld)  distance %6.2f ms  "
              "guard %7.2f ms, %zu flip queries %8.2f ms (%lld refused)\n",
              name, mesh.n_faces(), 1e3 * index, 1e3 * join, static_cast<long long>(pairs), 1e3 * distance,
              1e3 * build, mesh.n_edges(), 1e3 * query, static_cast<long long>(refused));
}

}  // namespace

int main(int argc, char** argv) {
  remesh::keep_freed_memory_for_reuse();  // as the processes that run jobs
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 5;
  const int threads = argc > 2 ? std::atoi(argv[2]) : 1;
  if (argc > 3 || rounds < 1 || threads < 1) {
    std::fprintf(stderr, "usage: quality_bench [ROUNDS [THREADS]] (both >= 1; default 5 1)\n");
    return 2;
  }
  std::printf("best of %d rounds, index and pairs on %d threads\n", rounds, threads);
  measure("sphere 100k", remesh::shapes::latlong_mesh(remesh::shapes::Sphere(1.0), 317, 317), rounds, threads);
  std::ifstream in(std::string(REMESH_REAL_DATA) + "/stanford-bunny.obj", std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!ss.str().empty())
    measure("stanford-bunny", remesh::io::decode_mesh(ss.str(), remesh::io::MeshFormat::obj), rounds, threads);
  return 0;
}

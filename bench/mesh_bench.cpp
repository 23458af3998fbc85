// TriMesh move cost (core/mesh/tri_mesh.h): move construction and move assignment of
// lat-long spheres of about 100k and 1M vertices, timed over many moves, with one copy of
// each for scale; and garbage collection after every 10th edge was collapsed, TriMesh's
// against the packaged library's (the best of 3 each). A plain program that prints figures (run: build/bin/mesh_bench [moves],
// default 100000).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <utility>

#include "core/mesh/tri_mesh.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace {

using remesh::TriMesh;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void report(const char* what, size_t vertices, int n, double s) {
  std::printf("%-28s %8zu vertices  %10d times  %12.1f ns each\n", what, vertices, n, 1e9 * s / n);
}

void measure(int n_theta, int moves) {
  TriMesh a = remesh::shapes::latlong_mesh(remesh::shapes::Sphere(1.0), n_theta, n_theta);
  const size_t nv = a.n_vertices();
  {  // construction: each round moves a into b and b back into a (one assignment)
    auto t0 = Clock::now();
    for (int i = 0; i < moves; ++i) {
      TriMesh b(std::move(a));
      a = std::move(b);
    }
    report("move construct + assign", nv, moves, seconds_since(t0));
  }
  {  // assignment alone: two meshes exchange contents
    TriMesh b;
    auto t0 = Clock::now();
    for (int i = 0; i < moves; ++i) {
      b = std::move(a);
      a = std::move(b);
    }
    report("move assign", nv, 2 * moves, seconds_since(t0));
  }
  {
    auto t0 = Clock::now();
    const TriMesh c = a;
    report("copy (for scale)", nv, 1, seconds_since(t0));
    if (c.n_vertices() != nv) std::abort();
  }
  if (a.n_vertices() != nv) std::abort();
  {
    TriMesh collapsed = a;
    for (auto e : collapsed.edges()) {
      const auto h = collapsed.halfedge_handle(e, 0);
      if (e.idx() % 10 == 0 && !collapsed.status(e).deleted() && collapsed.is_collapse_ok(h))
        collapsed.collapse(h);
    }
    double ours = 1e300, library = 1e300;
    for (int round = 0; round < 3; ++round) {
      TriMesh x = collapsed, y = collapsed;
      auto t0 = Clock::now();
      x.garbage_collection();
      ours = std::min(ours, seconds_since(t0));
      t0 = Clock::now();
      static_cast<TriMesh::Base&>(y).garbage_collection();
      library = std::min(library, seconds_since(t0));
      if (x.n_vertices() != y.n_vertices()) std::abort();
    }
    report("garbage collection (ours)", nv, 1, ours);
    report("garbage collection (library)", nv, 1, library);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const int moves = argc > 1 ? std::atoi(argv[1]) : 100000;
  measure(317, moves);   // 100,174 vertices
  measure(1001, moves);  // 1,000,002 vertices
  return 0;
}

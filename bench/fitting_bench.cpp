// Fitting benchmark: SurfaceFitter construction (all vertex fits, incl. one normal-refinement
// pass) and WALF projections per second on an icosphere of level 7 (163842 vertices), with
// one and two threads. Plain main; prints figures.
#include <chrono>
#include <ctime>
#include <string>
#include <cstdio>
#include <random>
#include <thread>
#include <vector>

#include "core/fitting/surface_fitter.h"
#include "core/shapes/generators.h"

using remesh::TriMesh;
using remesh::Vec3;
using remesh::VertexHandle;
using namespace remesh::fitting;

namespace {

double process_cpu() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  const int level = argc > 1 ? std::atoi(argv[1]) : 7;
  const TriMesh mesh = remesh::shapes::icosphere(level);
  const int nv = static_cast<int>(mesh.n_vertices());
  std::printf("icosphere level %d: %d vertices, %zu faces\n", level, nv, mesh.n_faces());
  {
    const auto t0 = std::chrono::steady_clock::now();
    TriMesh copy = mesh;
    std::printf("mesh copy alone: %.3f s\n", seconds_since(t0));
  }
  std::printf("construction = mesh copy + adjacency + fits (2 passes: area-weighted, then fitted normals)\n");
  std::printf("(the build machine is shared: wall times include waiting; CPU = process CPU time)\n");
  std::printf("  d  threads  wall best of 3 [s]  CPU [s]  vertices/s (wall)  wall s/100k  CPU s/100k\n");
  for (int d : {2, 3, 4}) {
    double t1 = 0;
    for (int threads : {1, 2}) {
      double best = 1e30, cpu = 1e30;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        const double c0 = process_cpu();
        const SurfaceFitter S(mesh, {.degree = d, .threads = threads});
        best = std::min(best, seconds_since(t0));
        cpu = std::min(cpu, process_cpu() - c0);
      }
      if (threads == 1) t1 = best;
      std::printf("  %d  %d        %.3f               %.3f    %.3e          %.3f        %.3f%s\n", d,
                  threads, best, cpu, nv / best, best * 1e5 / nv, cpu * 1e5 / nv,
                  threads == 2 ? (std::string("   speed-up ") + std::to_string(t1 / best)).c_str() : "");
    }
  }
  // projections
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  std::vector<Vec3> targets(nv);
  for (int d : {2, 4}) {
    const SurfaceFitter S(mesh, {.degree = d});
    const double h = S.mean_edge_length();
    for (int i = 0; i < nv; ++i) {
      const Vec3 n = S.normal(VertexHandle(i));
      Vec3 t(U(rng), U(rng), U(rng));
      t = (t - t.dot(n) * n).normalized();
      targets[i] = mesh.point(VertexHandle(i)) + 0.3 * h * t;
    }
    for (int threads : {1, 2}) {
      double best = 1e30;
      double sink = 0;
      for (int rep = 0; rep < 3; ++rep) {
        const auto t0 = std::chrono::steady_clock::now();
        std::vector<std::thread> pool;
        std::vector<double> part(threads, 0);
        for (int t = 0; t < threads; ++t)
          pool.emplace_back([&, t] {
            for (int i = t; i < nv; i += threads) part[t] += S.project(VertexHandle(i), targets[i]).x();
          });
        for (auto& th : pool) th.join();
        best = std::min(best, seconds_since(t0));
        for (double p : part) sink += p;
      }
      std::printf("  project d=%d threads=%d: %.3e projections/s (%.3f s for %d)  [%g]\n", d, threads,
                  nv / best, best, nv, sink * 0);
    }
    const auto t0 = std::chrono::steady_clock::now();
    double sink = 0;
    for (int i = 0; i < nv; i += 4) sink += S.project_global(targets[i]).x();
    std::printf("  project_global d=%d threads=1: %.3e projections/s (incl. lazy grid build) [%g]\n", d,
                (nv / 4) / seconds_since(t0), sink * 0);
  }
  return 0;
}

// Adaptation benchmark: the ~100k-vertex lat-long sphere adapted to half and twice its mean
// edge length; prints wall time, counts and the max vertex distance to the exact sphere.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/adapt/adapt.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

int main(int argc, char** argv) {
  using namespace remesh;
  const int degree = argc > 1 ? std::atoi(argv[1]) : 2;
  const shapes::Sphere sphere(1.0);
  const TriMesh input = shapes::latlong_mesh(sphere, 225, 448);
  const double h0 = quality::mean_edge_length(input);
  std::printf("input: %zu vertices, %zu faces, mean edge %.5f, WALF degree %d\n",
              input.n_vertices(), input.n_faces(), h0, degree);
  for (double factor : {0.5, 2.0}) {
    TriMesh mesh = input;
    const auto t0 = std::chrono::steady_clock::now();
    const adapt::AdaptResult r = adapt::adapt(mesh, {.h = factor * h0, .degree = degree});
    const double secs =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    double dmax = 0;
    for (VertexHandle v : mesh.vertices()) dmax = std::max(dmax, std::abs(mesh.point(v).norm() - 1));
    std::printf("h = %.2f x mean: %.2f s, %d rounds, %lld splits, %lld collapses -> %zu vertices, "
                "max |x|-1 = %.3e\n",
                factor, secs, r.rounds, static_cast<long long>(r.n_splits),
                static_cast<long long>(r.n_collapses), mesh.n_vertices(), dmax);
  }
  return 0;
}

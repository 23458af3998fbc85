// Adaptation benchmark: the ~100k-vertex lat-long sphere (225 x 448) adapted to half and to
// twice its mean edge length, (1) by adapt() alone (split/contract rounds) and (2) by the
// pipeline's adapt stage (adapt + flips + optimization, 5 outer iterations: what
// `remesh-client run --adapt --target-edge H` does, and what CGAL's isotropic_remeshing does
// with --iters 5), projecting onto the input's reconstruction (surface input, the default)
// and onto each iteration's (surface iteration). Prints wall time, counts, angles and the max vertex distance to the exact
// sphere. Optionally writes the input OBJ for a side-by-side run with the CGAL runner:
//   adapt_bench [degree] [--write-input FILE]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "core/adapt/adapt.h"
#include "core/io/mesh_io.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace {

using namespace remesh;

double max_dist(const TriMesh& mesh) {
  double dmax = 0;
  for (VertexHandle v : mesh.vertices()) dmax = std::max(dmax, std::abs(mesh.point(v).norm() - 1));
  return dmax;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

int main(int argc, char** argv) {
  int degree = 2;
  std::string write_input;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--write-input") && i + 1 < argc)
      write_input = argv[++i];
    else
      degree = std::atoi(argv[i]);
  }
  const shapes::Sphere sphere(1.0);
  const TriMesh input = shapes::latlong_mesh(sphere, 225, 448);
  if (!write_input.empty()) io::write_mesh_file(input, write_input);
  const double h0 = quality::mean_edge_length(input);
  std::printf("input: %zu vertices, %zu faces, mean edge %.6f, WALF degree %d\n",
              input.n_vertices(), input.n_faces(), h0, degree);
  for (double factor : {0.5, 2.0}) {
    TriMesh mesh = input;
    auto t0 = std::chrono::steady_clock::now();
    const adapt::AdaptResult r = adapt::adapt(mesh, {.h = factor * h0, .degree = degree});
    std::printf("adapt() h = %.2f x mean = %.6f: %.2f s, %d rounds%s, %lld splits, %lld "
                "collapses -> %zu vertices, max |x|-1 = %.3e\n",
                factor, factor * h0, seconds_since(t0), r.rounds,
                r.converged ? " (converged)" : "", static_cast<long long>(r.n_splits),
                static_cast<long long>(r.n_collapses), mesh.n_vertices(), max_dist(mesh));
    std::fflush(stdout);

    for (const auto surface : {pipeline::ReferenceSurface::input, pipeline::ReferenceSurface::iteration}) {
      pipeline::JobOptions o;
      o.adapt = true;
      o.target_edge = factor * h0;
      o.optimize_iterations = 5;
      o.degree = degree;
      o.surface = surface;
      t0 = std::chrono::steady_clock::now();
      const auto res = pipeline::run_pipeline(input, o);
      const double secs = seconds_since(t0);
      const auto q = quality::quality_report(res.mesh);
      std::printf("pipeline adapt stage (surface %s), 5 iterations, h = %.6f: %.2f s -> %zu "
                  "vertices, angles %.2f..%.2f deg, folds %lld, max |x|-1 = %.3e\n",
                  std::string(pipeline::surface_name(surface)).c_str(), o.target_edge, secs,
                  res.mesh.n_vertices(), q.min_angle_deg, q.max_angle_deg,
                  static_cast<long long>(q.folded), max_dist(res.mesh));
      for (const auto& t : res.timings)
        std::printf("   stage %s: %.2f s\n", t.stage.c_str(), t.seconds);
      std::fflush(stdout);
    }
  }
  return 0;
}

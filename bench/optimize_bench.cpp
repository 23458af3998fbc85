// Optimization benchmark: a 100k-vertex lat-long sphere (225 x 448), one full outer
// iteration at d = 2 (valence flips, Newton step + WALF projection, energy flips) on 1 and 2
// threads, projecting onto the WALF of every iteration (the paper; the fits are built in the
// iteration) or onto that of the input (the pipeline's default, surface = input; built once
// per job, outside the timing); then the accuracy after 5 iterations at d = 3 and 4 in both
// modes (max distance to the exact sphere, target <= 1e-8).
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "core/fitting/surface_fitter.h"
#include "core/optimize/optimize.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"

namespace {

using namespace remesh;

const TriMesh& sphere_mesh() {
  static const TriMesh m = shapes::latlong_mesh(*shapes::parse_reference("sphere:r=1"), 225, 448);
  return m;
}

// range(1): 0 = per-iteration WALF, 1 = the input's WALF (fixed reference).
void BM_OptimizeIteration(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  optimize::OptimizeOptions o;
  o.fit.degree = 2;
  o.threads = threads;
  if (state.range(1) == 1)
    o.reconstruction = fitting::reference_reconstruction(
        std::make_shared<const fitting::SurfaceFitter>(sphere_mesh(), fitting::FitOptions{.degree = 2}),
        fitting::ReconstructionKind::walf, /*hints=*/true);
  for (auto _ : state) {
    state.PauseTiming();
    TriMesh m = sphere_mesh();
    state.ResumeTiming();
    const auto r = optimize::optimize_iteration(m, o);
    benchmark::DoNotOptimize(r.max_displacement);
  }
  state.counters["vertices"] = static_cast<double>(sphere_mesh().n_vertices());
  state.counters["vertex_it_per_s"] = benchmark::Counter(
      static_cast<double>(sphere_mesh().n_vertices()) * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate);
}
BENCHMARK(BM_OptimizeIteration)
    ->ArgNames({"threads", "input_surface"})
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->Unit(benchmark::kSecond)->Iterations(2)->UseRealTime();

void BM_AccuracyAfterFiveIterations(benchmark::State& state) {
  const auto sphere = shapes::parse_reference("sphere:r=1");
  for (auto _ : state) {
    TriMesh m = sphere_mesh();
    optimize::OptimizeOptions o;
    o.fit.degree = static_cast<int>(state.range(0));
    o.threads = 2;
    const bool fixed = state.range(1) == 1;
    if (fixed)
      o.reconstruction = fitting::reference_reconstruction(
          std::make_shared<const fitting::SurfaceFitter>(m, o.fit), fitting::ReconstructionKind::walf,
          /*hints=*/true);
    const auto q0 = quality::quality_report(m);
    for (int it = 0; it < 5; ++it) {
      optimize::optimize_iteration(m, o);
      double d = 0;
      for (auto v : m.vertices()) d = std::max(d, std::abs(m.point(v).norm() - 1.0));
      std::printf("d=%lld %s, iteration %d: max |x| - 1 = %.3e\n",
                  static_cast<long long>(state.range(0)), fixed ? "input surface" : "per iteration",
                  it + 1, d);
    }
    double dmax = 0;
    VertexHandle worst;
    for (auto v : m.vertices()) {
      const double dv = std::abs(m.point(v).norm() - 1.0);
      if (dv > dmax) dmax = dv, worst = v;
    }
    std::printf("d=%lld: worst vertex %d at z = %.4f, valence %zu\n",
                static_cast<long long>(state.range(0)), worst.idx(), m.point(worst).z(),
                static_cast<size_t>(m.valence(worst)));
    const auto q = quality::quality_report(m);
    std::printf("d=%lld %s: 5 iterations on %zu vertices: max |x| - 1 = %.3e (target <= 1e-8); "
                "angles %.2f..%.2f -> %.2f..%.2f deg\n",
                static_cast<long long>(state.range(0)), fixed ? "input surface" : "per iteration",
                m.n_vertices(), dmax, q0.min_angle_deg,
                q0.max_angle_deg, q.min_angle_deg, q.max_angle_deg);
    state.counters["max_dist"] = dmax;
  }
}
BENCHMARK(BM_AccuracyAfterFiveIterations)
    ->ArgNames({"degree", "input_surface"})
    ->ArgsProduct({{3, 4}, {0, 1}})
    ->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

// Service throughput (a program that prints figures, not a test): one in-process server on
// 127.0.0.1:0 and the real client library.
//   BM_Transport/L: upload + download of an icosphere of level L through one Remesh stream,
//                   with a runner that returns the mesh unchanged (decode + encode included);
//   BM_Job/L:       the same through the real pipeline with no stages (input metrics).
// Run: build/bin/service_bench [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include <memory>

#include "client/remesh_client.h"
#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "server/server.h"

namespace {

using namespace remesh;

std::unique_ptr<server::Server> start(bool passthrough) {
  server::ServerConfig cfg;
  cfg.listen = "127.0.0.1:0";
  cfg.service.workers = 2;
  cfg.service.log = [](const std::string&) {};
  if (passthrough)
    cfg.service.runner = [](TriMesh mesh, const pipeline::JobOptions&,
                            const pipeline::ProgressCallback&, const CancelToken*) {
      pipeline::JobResult r;
      r.summary.stage = "summary";
      r.mesh = std::move(mesh);
      return r;
    };
  return std::make_unique<server::Server>(std::move(cfg));
}

void run(benchmark::State& state, bool passthrough) {
  auto srv = start(passthrough);
  client::ClientOptions o;
  o.server = "127.0.0.1:" + std::to_string(srv->port());
  o.timeout_s = 600;
  client::RemeshClient c(o);
  client::Job job;
  job.mesh = io::encode_mesh(shapes::icosphere(static_cast<int>(state.range(0))),
                             io::MeshFormat::obj);
  size_t bytes = 0;
  for (auto _ : state) {
    auto r = c.submit(job);
    bytes += job.mesh.size() + r.result.size();
    benchmark::DoNotOptimize(r.result.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(bytes));
  state.counters["mesh_MB"] = static_cast<double>(job.mesh.size()) / (1 << 20);
  srv->shutdown(std::chrono::milliseconds(100), std::chrono::milliseconds(100));
}

void BM_Transport(benchmark::State& state) { run(state, true); }
void BM_Job(benchmark::State& state) { run(state, false); }

BENCHMARK(BM_Transport)->DenseRange(3, 7)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Job)->DenseRange(3, 6)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

// Service overhead (a program that prints figures, not a test): what `submit` costs on top of
// `run` for the same job, and the loopback throughput of the chunked transfer.
//
//   run     = decode + run_pipeline + encode in-process (what `remesh-client run` does
//             between reading IN and writing OUT);
//   submit  = RemeshClient::submit of the same bytes to a remesh server on 127.0.0.1:0 in this
//             process (upload in chunks, decode on a worker, the pipeline, encode, result
//             chunks, summary);
//   overhead = submit - run. The server's JobSummary.total_seconds (admission to the end of
//             encoding) splits it: transfer = submit - total_seconds, server side =
//             total_seconds - run.
//
// The job: a 1001 x 1001 wavy height-field grid (1,002,001 vertices, 2,000,000 triangles, the
// mesh of io_bench), one optimize iteration, as OBJ and as lossless Draco (result in the
// input's format). Throughput: a server whose runner returns the mesh unchanged;
// (upload + download bytes) / (submit wall - total_seconds), for several upload chunk sizes.
//
// Worker isolation: the same small job (the cow, 2,930 vertices, 3 optimize iterations, OBJ)
// submitted to a server that runs it on its pool thread and to one that runs it in a
// remesh-worker process of its own (remesh-server's default); the difference is the cost of
// the isolation (process start, the job and its events over the socket pair).
//
// Run: build/bin/service_overhead_bench [grid_side=1001] [reps=3] [optimize_iterations=1]
//                                       [isolation_reps=9]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <memory>
#include <random>
#include <fstream>
#include <iterator>
#include <string>
#include <thread>
#include <vector>

#include "client/remesh_client.h"
#include "core/io/mesh_io.h"
#include "core/mesh/tri_mesh.h"
#include "core/pipeline/pipeline.h"
#include "server/server.h"

namespace {

using namespace remesh;
using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

/// n x n grid on a wavy height field with small random jitter (as in io_bench).
TriMesh make_grid(int n) {
  TriMesh m;
  m.reserve(static_cast<size_t>(n) * n, 3 * static_cast<size_t>(n) * n,
            2 * static_cast<size_t>(n) * n);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = double(i) / (n - 1), y = double(j) / (n - 1);
      m.add_vertex(Vec3(x + jitter(rng), y + jitter(rng), 0.1 * std::sin(6 * x) * std::cos(5 * y)));
    }
  auto id = [n](int i, int j) { return VertexHandle(i * n + j); };
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      m.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

std::unique_ptr<server::Server> start_server(bool passthrough, std::string worker_binary = {}) {
  server::ServerConfig cfg;
  cfg.service.worker_binary = std::move(worker_binary);
  cfg.listen = "127.0.0.1:0";
  cfg.service.workers = 1;
  cfg.service.max_mesh_bytes = 1ull << 30;
  cfg.service.job_time_limit_s = 0;
  cfg.service.log = [](const std::string&) {};
  if (passthrough)
    cfg.service.runner = [](TriMesh mesh, const pipeline::JobOptions&,
                            const pipeline::ProgressCallback&, const CancelToken*) {
      pipeline::JobResult r;
      r.summary.stage = "summary";
      r.summary.vertices = static_cast<int64_t>(mesh.n_vertices());
      r.mesh = std::move(mesh);
      return r;
    };
  return std::make_unique<server::Server>(std::move(cfg));
}

client::ClientOptions client_options(const server::Server& s, size_t chunk_bytes) {
  client::ClientOptions o;
  o.server = "127.0.0.1:" + std::to_string(s.port());
  o.timeout_s = 3600;
  o.retries = 0;
  o.chunk_bytes = chunk_bytes;
  return o;
}

/// Process CPU seconds (all threads: client, gRPC, server workers, pipeline).
double cpu_now() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }

double mb(size_t bytes) { return static_cast<double>(bytes) / 1e6; }

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

/// The small job on a pool thread and in a worker process, alternating, `reps` times each.
void isolation_overhead(int reps) {
  std::ifstream in(std::string(REMESH_REAL_DATA) + "/spot.obj", std::ios::binary);
  const std::string obj((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto thread_srv = start_server(false);
  auto process_srv = start_server(false, REMESH_WORKER_BIN);
  client::Job job;
  job.mesh = obj;
  job.options.optimize_iterations = 3;
  std::vector<double> t_thread, t_process;
  std::string bytes_thread, bytes_process;
  auto once = [&](server::Server& s, std::vector<double>& times, std::string& bytes) {
    // A pause before each job, as between the jobs of a server that is not saturated: the
    // worker for the next job has started and warmed up by then.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    client::RemeshClient c(client_options(s, 256u << 10));
    const auto t0 = Clock::now();
    bytes = c.submit(job).result;
    times.push_back(seconds_since(t0));
  };
  for (int r = 0; r < reps; ++r) {
    if (r % 2 == 0) {
      once(*thread_srv, t_thread, bytes_thread);
      once(*process_srv, t_process, bytes_process);
    } else {
      once(*process_srv, t_process, bytes_process);
      once(*thread_srv, t_thread, bytes_thread);
    }
  }
  const double a = median(t_thread), b = median(t_process);
  std::printf("worker isolation: spot.obj (%zu bytes), 3 optimize iterations, %d rep(s) each\n",
              obj.size(), reps);
  std::printf("%-10s %9s %9s %9s\n", "jobs_on", "median_s", "best_s", "worst_s");
  std::printf("%-10s %9.3f %9.3f %9.3f\n", "thread", a,
              *std::min_element(t_thread.begin(), t_thread.end()),
              *std::max_element(t_thread.begin(), t_thread.end()));
  std::printf("%-10s %9.3f %9.3f %9.3f\n", "process", b,
              *std::min_element(t_process.begin(), t_process.end()),
              *std::max_element(t_process.begin(), t_process.end()));
  std::printf("overhead of the worker process: %.3f s = %.1f %% of the job (median); results %s\n\n",
              b - a, 100 * (b - a) / a, bytes_thread == bytes_process ? "byte-identical" : "DIFFER");
  thread_srv->shutdown(std::chrono::milliseconds(100), std::chrono::milliseconds(100));
  process_srv->shutdown(std::chrono::milliseconds(100), std::chrono::milliseconds(100));
}

}  // namespace

int main(int argc, char** argv) {
  const int side = argc > 1 ? std::atoi(argv[1]) : 1001;
  const int reps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 3;
  const int iterations = argc > 3 ? std::atoi(argv[3]) : 1;
  isolation_overhead(argc > 4 ? std::max(1, std::atoi(argv[4])) : 9);
  const TriMesh mesh = make_grid(side);
  std::printf("mesh: %zu vertices, %zu triangles; job: %d optimize iteration(s); %d rep(s)\n",
              mesh.n_vertices(), mesh.n_faces(), iterations, reps);
  std::printf("wall seconds, best of the reps (the machine may be shared); *_cpu: process CPU\n"
              "seconds of the same rep, every thread (client, gRPC, server, pipeline)\n\n");

  pipeline::JobOptions options;
  options.optimize_iterations = iterations;
  io::EncodeOptions lossless;
  lossless.draco_quantization_bits = 0;

  auto srv = start_server(false);
  std::printf("%-6s %7s %7s %7s %8s %8s %9s %10s %9s %8s %10s %8s\n", "input", "in_MB",
              "out_MB", "run_s", "submit_s", "overhead", "overhead%", "transfer_s", "server_s",
              "run_cpu", "submit_cpu", "cpu_diff");
  for (const auto format : {io::MeshFormat::obj, io::MeshFormat::draco}) {
    const std::string bytes = io::encode_mesh(mesh, format, lossless);
    double best_run = 1e300, best_submit = 1e300, best_total = 1e300, run_cpu = 0, submit_cpu = 0;
    size_t out_bytes = 0;
    auto run_once = [&] {
      const auto t0 = Clock::now();
      const double c0 = cpu_now();
      {
        TriMesh m = io::decode_mesh(bytes, format);
        auto result = pipeline::run_pipeline(std::move(m), options);
        result.mesh.garbage_collection();
        out_bytes = io::encode_mesh(result.mesh, format, lossless).size();
      }
      const double run_s = seconds_since(t0);
      if (run_s < best_run) {
        best_run = run_s;
        run_cpu = cpu_now() - c0;
      }
    };
    auto submit_once = [&] {
      client::RemeshClient c(client_options(*srv, 256u << 10));
      client::Job job;
      job.mesh = bytes;
      job.input_format = std::string(io::format_name(format));
      job.options = options;
      job.draco_bits = 0;
      const auto t0 = Clock::now();
      const double c0 = cpu_now();
      const auto out = c.submit(job);
      const double submit_s = seconds_since(t0);
      if (submit_s < best_submit) {
        best_submit = submit_s;
        best_total = out.total_seconds;
        submit_cpu = cpu_now() - c0;
      }
      if (out_bytes && out.result.size() != out_bytes)
        std::printf("note: %s result sizes differ: run %zu, submit %zu bytes\n",
                    std::string(io::format_name(format)).c_str(), out_bytes, out.result.size());
    };
    for (int r = 0; r < reps; ++r) {  // alternating order, so neither side always goes first
      if (r % 2 == 0) {
        run_once();
        submit_once();
      } else {
        submit_once();
        run_once();
      }
    }
    const double overhead = best_submit - best_run;
    std::printf("%-6s %7.1f %7.1f %7.2f %8.2f %8.2f %8.1f%% %10.2f %9.2f %8.2f %10.2f %8.2f\n",
                std::string(io::format_name(format)).c_str(), mb(bytes.size()), mb(out_bytes),
                best_run, best_submit, overhead, 100 * overhead / best_run,
                best_submit - best_total, best_total - best_run, run_cpu, submit_cpu,
                submit_cpu - run_cpu);
  }
  srv->shutdown(std::chrono::milliseconds(100), std::chrono::milliseconds(100));
  srv.reset();

  // Chunked transfer on loopback: the mesh comes back unchanged (decode and encode on the
  // server are inside total_seconds and so left out of the transfer time).
  std::printf("\nloopback chunked transfer (OBJ up and the same mesh as OBJ back; %d rep(s))\n",
              std::max(reps, 3));
  std::printf("%-10s %9s %9s %10s %9s\n", "chunk_KiB", "up_MB", "down_MB", "transfer_s", "MB/s");
  auto pass = start_server(true);
  const std::string obj = io::encode_mesh(mesh, io::MeshFormat::obj);
  for (const size_t chunk : {size_t(64) << 10, size_t(256) << 10, size_t(1) << 20}) {
    client::RemeshClient c(client_options(*pass, chunk));
    client::Job job;
    job.mesh = obj;
    double best = 1e300;
    size_t down = 0;
    for (int r = 0; r < std::max(reps, 3); ++r) {
      const auto t0 = Clock::now();
      const auto out = c.submit(job);
      best = std::min(best, seconds_since(t0) - out.total_seconds);
      down = out.result.size();
    }
    std::printf("%-10zu %9.1f %9.1f %10.3f %9.1f\n", chunk >> 10, mb(obj.size()), mb(down), best,
                mb(obj.size() + down) / best);
  }
  pass->shutdown(std::chrono::milliseconds(100), std::chrono::milliseconds(100));
  return 0;
}

// remesh-server: flags (docs/ARCHITECTURE.md §6) -> ServerConfig -> Server; waits for SIGTERM/SIGINT,
// then shuts down gracefully and exits 0.
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <CLI/CLI.hpp>
#include <OpenMesh/Core/System/omstream.hh>
#include <pthread.h>
#include <unistd.h>

#include "server/server.h"
#include "server/worker_process.h"

namespace {

std::string read_file(const std::string& path, const char* what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(std::string(what) + ": cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

void write_port_file(const std::string& path, int port) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << port << "\n";
    if (!out) throw std::runtime_error("port-file: cannot write " + tmp);
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0)
    throw std::runtime_error("port-file: cannot rename to " + path);
}

}  // namespace

int main(int argc, char** argv) {
  remesh::server::ServerConfig cfg;
  auto& svc = cfg.service;
  std::string port_file, tls_cert, tls_key, token_file;
  double drain_s = 10, grace_s = 3;
  CLI::App app{"remesh-server: the high-order surface remeshing gRPC service"};
  app.add_option("--listen", cfg.listen, "HOST:PORT to listen on (port 0 = a free port)")
      ->capture_default_str();
  app.add_option("--port-file", port_file, "write the bound port here once serving");
  app.add_option("--workers", svc.workers, "worker threads (jobs run at once)")
      ->capture_default_str()->check(CLI::Range(1, 1024));
  app.add_option("--max-queue", svc.max_queue, "jobs that may wait beyond the running ones")
      ->capture_default_str()->check(CLI::Range(0, 1 << 20));
  app.add_option("--max-mesh-bytes", svc.max_mesh_bytes, "largest mesh upload, bytes")
      ->capture_default_str();
  app.add_option("--max-vertices", svc.max_vertices, "largest input vertex count")
      ->capture_default_str();
  app.add_option("--max-iterations", svc.max_iterations, "largest total iterations of a job")
      ->capture_default_str()->check(CLI::Range(1, 1 << 30));
  app.add_option("--max-streams", cfg.max_streams, "concurrent HTTP/2 streams per connection")
      ->capture_default_str()->check(CLI::Range(1, 1 << 20));
  app.add_option("--job-time-limit", svc.job_time_limit_s, "per-job time limit, s (0 = none)")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--health-port", cfg.health_port,
                 "plaintext health-only listener port (for container probes; 0 = a free port)");
  app.add_option("--tls-cert", tls_cert, "PEM certificate chain (TLS)")->check(CLI::ExistingFile);
  app.add_option("--tls-key", tls_key, "PEM private key (TLS)")->check(CLI::ExistingFile);
  app.add_option("--auth-token-file", token_file, "require 'authorization: Bearer <token>'")
      ->check(CLI::ExistingFile);
  double memory_limit_mib = 0;
  app.add_option("--job-memory-limit", memory_limit_mib,
                 "per-job memory limit, MiB: the address space of the job's worker process "
                 "(0 = none); a job past it fails with RESOURCE_EXHAUSTED")
      ->capture_default_str()->check(CLI::Range(0.0, 1e9));
  svc.worker_binary = remesh::server::default_worker_binary();
  app.add_option("--worker-binary", svc.worker_binary,
                 "the remesh-worker executable each job runs in")
      ->capture_default_str();
  bool in_process = false;
  app.add_flag("--in-process-jobs", in_process,
               "run jobs on the server's own threads (no worker processes: a crashing job "
               "takes the server down; for debugging)");
  app.add_flag("--enable-test-faults", svc.test_fault_hooks,
               "honour the test-only fault tags fault:segv|abort|hang|alloc (tests only)");
  double max_age_s = 0;
  app.add_option("--max-connection-age", max_age_s,
                 "send GOAWAY after a connection is this old, s (0 = never; for load balancing)")
      ->check(CLI::Range(0.0, 2e6));
  app.add_option("--drain-timeout", drain_s, "on SIGTERM: wait this long for running jobs, s")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  app.add_option("--shutdown-grace", grace_s, "then cancel RPCs still open after this, s")
      ->capture_default_str()->check(CLI::NonNegativeNumber);
  CLI11_PARSE(app, argc, argv);
  cfg.max_connection_age_ms = static_cast<int>(max_age_s * 1000);
  svc.job_memory_limit_bytes = static_cast<uint64_t>(memory_limit_mib * 1024 * 1024);
  if (in_process) svc.worker_binary.clear();
  if (!svc.worker_binary.empty() && ::access(svc.worker_binary.c_str(), X_OK) != 0) {
    std::cerr << "remesh-server: error: --worker-binary " << svc.worker_binary
              << " is not an executable (build remesh-worker, or pass --in-process-jobs)"
              << std::endl;
    return 1;
  }

  // Block the stop signals in every thread (gRPC and the pool inherit this); main waits.
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGTERM);
  sigaddset(&stop_signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  omlog().disable();
  omout().disable();
  omerr().disable();

  try {
    if (!tls_cert.empty()) cfg.tls_cert_pem = read_file(tls_cert, "tls-cert");
    if (!tls_key.empty()) cfg.tls_key_pem = read_file(tls_key, "tls-key");
    if (!token_file.empty()) {
      svc.auth_token = trim(read_file(token_file, "auth-token-file"));
      if (svc.auth_token.empty()) throw std::runtime_error("auth-token-file: the file is empty");
    }
    remesh::server::Server server(std::move(cfg));
    if (!port_file.empty()) write_port_file(port_file, server.port());
    std::cerr << "{\"event\":\"serving\",\"port\":" << server.port();
    if (server.health_port() > 0) std::cerr << ",\"health_port\":" << server.health_port();
    std::cerr << ",\"workers\":" << server.service().options().workers << ",\"isolation\":\""
              << (server.service().options().worker_binary.empty() ? "thread" : "process") << "\"}" << std::endl;
    int sig = 0;
    sigwait(&stop_signals, &sig);
    std::cerr << "{\"event\":\"shutdown\",\"signal\":" << sig << "}" << std::endl;
    server.shutdown(std::chrono::milliseconds(static_cast<long long>(drain_s * 1000)),
                    std::chrono::milliseconds(static_cast<long long>(grace_s * 1000)));
    std::cerr << "{\"event\":\"stopped\"}" << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "remesh-server: error: " << e.what() << std::endl;
    return 1;
  }
}

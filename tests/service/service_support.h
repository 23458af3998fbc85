#pragma once
/// @file service_support.h
/// TEST SUPPORT ONLY: the in-process server fixture and helpers of the service tests
/// (service_test.cpp, service_scheduling_test.cpp). Slow jobs use an injected runner
/// (ServiceOptions::runner) that emits one metrics event per 10 ms until cancelled, so
/// cancellation and limits are tested without depending on the speed of the real stages.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <sstream>
#include <mutex>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "client/remesh_client.h"
#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "core/util/errors.h"
#include "server/server.h"
#include "tests/support/server_process.h"

namespace remesh::service_test {

using namespace std::chrono_literals;
using client::RemeshError;
using Clock = std::chrono::steady_clock;

inline std::string sphere_obj(int level) {
  return io::encode_mesh(shapes::icosphere(level), io::MeshFormat::obj);
}

/// A runner that iterates every 10 ms until cancelled, or for optimize_iterations iterations
/// when that is > 0.
inline server::JobRunner slow_runner(std::atomic<int>* started = nullptr) {
  return [started](TriMesh mesh, const pipeline::JobOptions& o,
                   const pipeline::ProgressCallback& progress, const CancelToken* cancel) {
    if (started) ++*started;
    pipeline::JobResult r;
    for (int i = 0;; ++i) {
      if (cancel && cancel->is_cancelled()) throw Cancelled("slow runner cancelled");
      pipeline::IterationMetrics m;
      m.stage = "optimize";
      m.iteration = i;
      m.vertices = static_cast<int64_t>(mesh.n_vertices());
      m.faces = static_cast<int64_t>(mesh.n_faces());
      if (progress) progress(m);
      std::this_thread::sleep_for(10ms);
      if (o.optimize_iterations > 0 && i + 1 >= o.optimize_iterations) break;
    }
    r.summary.stage = "summary";
    r.summary.vertices = static_cast<int64_t>(mesh.n_vertices());
    r.timings.push_back({.stage = "optimize", .seconds = 0.01, .iterations = 1});
    r.mesh = std::move(mesh);
    return r;
  };
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

class ServiceTest : public ::testing::Test {
 protected:
  void start(server::ServiceOptions options = {}, int health_port = -1,
             std::string tls_cert = {}, std::string tls_key = {}) {
    server::ServerConfig cfg;
    cfg.listen = "127.0.0.1:0";
    cfg.health_port = health_port;
    cfg.tls_cert_pem = std::move(tls_cert);
    cfg.tls_key_pem = std::move(tls_key);
    options.log = [this](const std::string& line) {
      std::lock_guard lock(log_mu_);
      log_.push_back(line);
    };
    cfg.service = std::move(options);
    server_ = std::make_unique<server::Server>(std::move(cfg));
  }
  void TearDown() override {
    if (server_) server_->shutdown(200ms, 500ms);
  }
  client::ClientOptions client_options() const {
    client::ClientOptions o;
    o.server = "127.0.0.1:" + std::to_string(server_->port());
    // Every call has a deadline; x4 under sanitizers: under TSan, with ctest -j2 beside it,
    // BigMeshInManyChunks (a 6 MB OBJ) took 37 s once against 11 s alone.
    o.timeout_s = test_support::kSanitized ? 120 : 30;
    o.retries = 0;
    return o;
  }
  client::Job job(std::string mesh) const {
    client::Job j;
    j.mesh = std::move(mesh);
    j.input_format = "obj";
    return j;
  }
  RemeshError submit_error(const client::Job& j, client::ClientOptions o = {}) {
    if (o.server == client::ClientOptions{}.server) o = client_options();
    client::RemeshClient c(o);
    try {
      c.submit(j);
    } catch (const RemeshError& e) {
      return e;
    }
    ADD_FAILURE() << "the job succeeded";
    return RemeshError(0, "OK", "");
  }
  std::vector<std::string> logs() {
    std::lock_guard lock(log_mu_);
    return log_;
  }

  std::unique_ptr<server::Server> server_;
  std::mutex log_mu_;
  std::vector<std::string> log_;
};

/// Holds every job at its start until opened (or the job is cancelled), then runs the real
/// pipeline: admission is decided while nothing can finish, so the count of refused jobs
/// does not depend on timing.
struct Gate {
  std::mutex mu;
  std::condition_variable cv;
  bool open = false;
  int waiting = 0;
  void release() {
    {
      std::lock_guard lock(mu);
      open = true;
    }
    cv.notify_all();
  }
  int n_waiting() {
    std::lock_guard lock(mu);
    return waiting;
  }
  void wait(const CancelToken* cancel) {
    std::unique_lock lock(mu);
    ++waiting;
    while (!open) {
      if (cancel && cancel->is_cancelled()) {
        --waiting;
        throw Cancelled("gate: cancelled while held");
      }
      cv.wait_for(lock, 10ms);
    }
    --waiting;
  }
};

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace remesh::service_test

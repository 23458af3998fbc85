#pragma once
/// @file remesh_service.h
/// The remesh.v1.Remesher service (callback API): one ServerBidiReactor per job stream, jobs
/// run on our own WorkerPool. Each pool thread supervises one job; with
/// ServiceOptions::worker_binary set (remesh-server's default) the job itself runs in a worker
/// process of its own (worker_process.h), so that a crash, runaway allocation or hang fails
/// only that job. Constructible without main (tests register the same object).
/// The service layer holds no geometry: proto -> core (proto_convert), execute_job (decode,
/// run_pipeline, encode), exceptions -> status (status.h).
/// Threads (docs/ARCHITECTURE.md §6): the reactions, on gRPC's callback threads, only check
/// the JobSpec, collect the chunks (scanning each for the vertex count it declares) and queue
/// the job; its decode and everything after run on a pool thread or its worker process.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>

#include "core/pipeline/pipeline.h"
#include "remesh/v1/remesh.grpc.pb.h"
#include "server/job_exec.h"
#include "server/worker_pool.h"
#include "server/worker_process.h"

namespace remesh::server {

struct ServiceOptions {
  int workers = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  int max_queue = 8;                          ///< jobs that may wait beyond the running ones
  uint64_t max_mesh_bytes = 256ull << 20;     ///< cap on JobSpec.total_bytes
  int64_t max_vertices = 10'000'000;          ///< cap on decoded input vertices
  int max_iterations = 1000;                  ///< cap on a job's total iterations
  double job_time_limit_s = 600;              ///< per-job limit (0 = none)
  std::string auth_token;                     ///< non-empty: require "authorization: Bearer <t>"
  bool tls = false;                           ///< reported by GetServerInfo only
  int max_streams = 16;                       ///< reported by GetServerInfo only
  uint32_t max_message_bytes = 4u << 20;      ///< reported by GetServerInfo only
  int retry_after_ms = 1000;                  ///< trailing metadata on a full queue
  size_t result_chunk_bytes = 256u << 10;     ///< size of result_chunk events
  /// remesh-worker's path: each job runs in a process of its own. Empty = jobs run on the
  /// pool threads themselves (library use and tests that inject a runner).
  std::string worker_binary;
  uint64_t job_memory_limit_bytes = 0;        ///< worker address-space limit (0 = none)
  bool test_fault_hooks = false;              ///< workers honour "fault:*" tags (tests only)
  JobRunner runner;                           ///< in-process jobs only; empty = run_pipeline
  /// One structured line per job; empty = write to stderr.
  std::function<void(const std::string&)> log;
};

class RemesherService final : public v1::Remesher::CallbackService {
 public:
  explicit RemesherService(ServiceOptions options = {});
  ~RemesherService() override;  ///< stops the pool (after the gRPC server has shut down)

  grpc::ServerBidiReactor<v1::RemeshRequest, v1::RemeshEvent>* Remesh(
      grpc::CallbackServerContext* context) override;
  grpc::ServerUnaryReactor* GetServerInfo(grpc::CallbackServerContext* context,
                                          const v1::GetServerInfoRequest* request,
                                          v1::ServerInfo* response) override;

  /// Refuse new jobs with UNAVAILABLE (graceful shutdown, first step).
  void begin_drain() { draining_ = true; }
  /// Waits until no job is queued or running, or until `deadline`; true when idle.
  bool wait_idle(std::chrono::steady_clock::time_point deadline) const;
  /// Cancels every job still running or queued (they end with UNAVAILABLE).
  void cancel_all();
  /// Stops the worker pool (call after the gRPC server's Shutdown()).
  void stop() { pool_.stop(); }

  const ServiceOptions& options() const { return options_; }
  int queue_depth() const { return pool_.queue_depth(); }
  int running_jobs() const { return pool_.running(); }

  class Job;  // the per-stream reactor (remesh_service.cc)

 private:
  friend class Job;
  bool authorized(const grpc::CallbackServerContext* context) const;
  void log(const std::string& line) const;

  ServiceOptions options_;
  WorkerPool pool_;
  std::unique_ptr<WorkerStarter> starter_;  // worker processes (null: jobs on pool threads)
  std::atomic<bool> draining_{false};
  std::atomic<uint64_t> next_job_{1};
  mutable std::mutex jobs_mu_;
  std::set<Job*> jobs_;  // live reactors, for cancel_all()
};

}  // namespace remesh::server

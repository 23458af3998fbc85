#pragma once
/// @file worker_process.h
/// Each job in its own process: the server's pool thread starts `remesh-worker`, sends it the
/// JobSpec and the upload over a socket pair, relays the events it streams back, and watches
/// it. A crash, abort, runaway allocation or hang in a decoder or a stage (third-party code
/// included) ends only that job: the worker's death is reported as INTERNAL naming the
/// signal, an allocation past the job memory limit (RLIMIT_AS, set by the worker on itself
/// before it reads the job) as RESOURCE_EXHAUSTED, a worker still running past the job's
/// deadline is killed and reported as DEADLINE_EXCEEDED, a cancelled job's worker is killed.
///
/// Workers are started ahead of their jobs (WorkerStarter keeps one loaded (symbols bound) and
/// waiting per pool thread; the next one starts when a job ends), so a job does not wait for a
/// process to start; each worker still runs exactly one job and exits.
///
/// The wire between the two processes (file descriptor 3 in the worker) is a sequence of
/// frames: one type byte, a little-endian uint64 length, the payload. Server to worker: 'T'
/// (the milliseconds left before the job's deadline, int64; 0 = none), 'J' (the serialized
/// JobSpec), then 'M' (the mesh bytes). Worker to server: 'D' (decoded
/// input: two int64, vertices and faces), 'E' (a serialized RemeshEvent with metrics), then
/// either 'H' (the result_header event), 'R' (result bytes), 'P' (report bytes), 'Z' (the
/// summary event) — or 'S' (a failure: uint32 grpc status code, then the message).

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "core/util/cancel.h"
#include "remesh/v1/remesh.pb.h"
#include "server/job_exec.h"

namespace remesh::server {

/// How the server starts a worker for one job.
struct WorkerLaunch {
  std::string binary;               ///< path of remesh-worker
  int64_t max_vertices = 0;         ///< the server's cap on decoded vertices
  int max_iterations = 1000;        ///< the server's cap on a job's iterations
  uint64_t max_mesh_bytes = 0;      ///< the server's cap on the upload
  uint64_t memory_limit_bytes = 0;  ///< RLIMIT_AS of the worker (0 = none)
  bool fault_hooks = false;         ///< honour the test-only fault tags (see worker_main.cc)
};

struct StartedWorker;  // worker_process.cc

/// Starts workers ahead of their jobs: keeps up to `warm` of them loaded and waiting.
class WorkerStarter {
 public:
  WorkerStarter(WorkerLaunch launch, int warm);
  ~WorkerStarter();  ///< kills and reaps the waiting workers
  WorkerStarter(const WorkerStarter&) = delete;
  WorkerStarter& operator=(const WorkerStarter&) = delete;

  /// A waiting worker, or a new one when none waits.
  /// @throws RpcError INTERNAL when no process can be started.
  std::unique_ptr<StartedWorker> take();
  /// Starts a worker to wait, unless `warm` already do (called after each job).
  void replenish();
  const WorkerLaunch& launch() const { return launch_; }

 private:
  const WorkerLaunch launch_;
  const int warm_;
  std::mutex mu_;
  std::vector<std::unique_ptr<StartedWorker>> waiting_;
};

/// Runs the job in a worker process from `starter` and waits for it. `on_metrics` gets every metrics
/// event as it arrives (on this thread); `on_decoded` the input's size. `cancel`'s deadline
/// is the job's: the worker enforces it itself and is killed 2 s after it if still running;
/// an explicit cancel kills it at once. A worker still there 2 s after its complete answer
/// (its summary or its failure status) is killed too, and the answer stands.
/// @throws RpcError with the worker's status (its own failure, or the way it died),
///         Cancelled when `cancel` stopped it.
JobOutput run_in_worker(WorkerStarter& starter, const v1::JobSpec& spec, std::string input,
                        const std::function<void(v1::RemeshEvent)>& on_metrics,
                        const std::function<void(int64_t, int64_t)>& on_decoded,
                        const CancelToken& cancel);

/// The worker's side of the frames (worker_main.cc and the tests).
namespace worker_wire {
/// Writes one frame to `fd` (blocking). @return false when the peer is gone.
bool write_frame(int fd, char type, std::string_view payload);
/// Reads one frame from `fd` (blocking); nullopt at end of stream or on a malformed frame.
struct Frame {
  char type = 0;
  std::string payload;
};
std::optional<Frame> read_frame(int fd);
}  // namespace worker_wire

/// The default worker binary: remesh-worker beside the running executable.
std::string default_worker_binary();

}  // namespace remesh::server

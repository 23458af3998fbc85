#pragma once
/// @file remesh_client.h
/// Client library of the remeshing service: mesh bytes + JobOptions in, result bytes +
/// metrics out (one Remesh stream per attempt), with deadlines, a progress callback,
/// cancellation and retries with backoff on UNAVAILABLE / RESOURCE_EXHAUSTED(queue full).

#include <chrono>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/pipeline/metrics.h"
#include "core/pipeline/pipeline.h"
#include "core/util/cancel.h"

namespace remesh::client {

struct ClientOptions {
  std::string server = "127.0.0.1:50051";  ///< HOST:PORT (any gRPC target)
  double timeout_s = 0;          ///< deadline per attempt (0 = none)
  int retries = 3;               ///< extra attempts on UNAVAILABLE / queue full
  int backoff_ms = 200;          ///< first backoff; doubles per retry, with jitter
  int max_backoff_ms = 5000;     ///< cap of one backoff (a larger retry-after-ms wins)
  size_t chunk_bytes = 256u << 10;  ///< upload chunk size (<= 1 MiB)
  std::string auth_token;        ///< sent as "authorization: Bearer <token>" when set
  std::string tls_root_pem;      ///< non-empty: TLS with these root certificates
  std::string tls_target_name;   ///< TLS name override (test certificates only)
  bool round_robin = false;      ///< gRPC round_robin over every address the target resolves to
};

/// A mesh job, in the wire's terms: formats by name ("obj", "draco", "ply", "off", "stl", "glb";
/// output also "msh", "vtu"; "" = same as input).
struct Job {
  std::string mesh;             ///< the input bytes
  std::string input_format = "obj";
  std::string output_format;    ///< "" = the input format
  pipeline::JobOptions options;
  int draco_bits = 0;           ///< Draco output quantization (0 = lossless); also GLB
  bool glb_uncompressed = false;  ///< GLB output without Draco compression
  bool report = false;          ///< also return the HTML report (JobOutcome::report)
  double time_limit_s = 0;      ///< 0 = the server's limit
  std::string tag;              ///< copied into the server's log line
};

struct JobOutcome {
  std::string job_id;
  int queue_position = 0;
  std::string result;           ///< result bytes in `result_format`
  std::string result_format;
  std::string report;           ///< the HTML report, when Job::report
  std::vector<pipeline::IterationMetrics> history;  ///< as streamed (last attempt)
  pipeline::IterationMetrics summary;
  std::vector<pipeline::StageTiming> timings;
  std::vector<std::string> warnings;
  double total_seconds = 0;
  int attempts = 0;
  std::string peer;             ///< the server's address as gRPC saw it ("ipv4:127.0.0.1:5001")
};

/// A failed call: the gRPC status code (its name in `code_name`) and message.
class RemeshError : public std::runtime_error {
 public:
  RemeshError(int code, std::string code_name, const std::string& message, int retry_after_ms = 0)
      : std::runtime_error(code_name + ": " + message),
        code(code), code_name(std::move(code_name)), message(message),
        retry_after_ms(retry_after_ms) {}
  int code;               ///< grpc::StatusCode value
  std::string code_name;  ///< "INVALID_ARGUMENT", ...
  std::string message;    ///< the server's message
  int retry_after_ms;     ///< from trailing metadata "retry-after-ms" (0 = none)
};

struct ServerInfo {
  std::string version;
  std::vector<std::string> input_formats, output_formats, stages;
  uint64_t max_mesh_bytes = 0;
  int64_t max_vertices = 0;
  int max_iterations = 0;
  double job_time_limit_s = 0;
  int workers = 0, queue_capacity = 0, queue_depth = 0, running_jobs = 0;
  bool auth_required = false, tls = false;
};

using ProgressCallback = pipeline::ProgressCallback;

class RemeshClient {
 public:
  explicit RemeshClient(ClientOptions options);
  ~RemeshClient();
  RemeshClient(const RemeshClient&) = delete;
  RemeshClient& operator=(const RemeshClient&) = delete;

  /// Runs one job on the server. `progress` gets every IterationMetrics as it arrives (on
  /// the calling thread; on retry, metrics restart). `cancel` (optional) cancels the RPC,
  /// which cancels the job on the server.
  /// @throws RemeshError (the final status after retries), InvalidInput on a bad Job.
  JobOutcome submit(const Job& job, const ProgressCallback& progress = {},
                    const CancelToken* cancel = nullptr);
  /// GetServerInfo. @throws RemeshError.
  ServerInfo info();
  /// grpc.health.v1 Check of `service` ("remesh.v1.Remesher" by default; "" = the server):
  /// "SERVING", "NOT_SERVING", "SERVICE_UNKNOWN", ... @throws RemeshError on RPC failure.
  std::string health(const std::string& service = "remesh.v1.Remesher");

  const ClientOptions& options() const { return options_; }

 private:
  struct Impl;
  ClientOptions options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace remesh::client

#include "client/remesh_client.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <random>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "core/util/errors.h"
#include "grpc/health/v1/health.grpc.pb.h"
#include "remesh/v1/remesh.grpc.pb.h"
#include "server/proto_convert.h"

namespace remesh::client {
namespace {

std::string status_code_name(grpc::StatusCode c) {
  static const char* names[] = {"OK",
                                "CANCELLED",
                                "UNKNOWN",
                                "INVALID_ARGUMENT",
                                "DEADLINE_EXCEEDED",
                                "NOT_FOUND",
                                "ALREADY_EXISTS",
                                "PERMISSION_DENIED",
                                "RESOURCE_EXHAUSTED",
                                "FAILED_PRECONDITION",
                                "ABORTED",
                                "OUT_OF_RANGE",
                                "UNIMPLEMENTED",
                                "INTERNAL",
                                "UNAVAILABLE",
                                "DATA_LOSS",
                                "UNAUTHENTICATED"};
  const int i = static_cast<int>(c);
  return i >= 0 && i <= 16 ? names[i] : "CODE_" + std::to_string(i);
}

RemeshError error_from(const grpc::Status& s, const grpc::ClientContext* ctx) {
  int retry_after = 0;
  if (ctx) {
    const auto& md = ctx->GetServerTrailingMetadata();
    if (auto it = md.find("retry-after-ms"); it != md.end()) {
      try {
        retry_after = std::stoi(std::string(it->second.data(), it->second.size()));
      } catch (...) {
        retry_after = 0;
      }
    }
  }
  return RemeshError(static_cast<int>(s.error_code()), status_code_name(s.error_code()),
                     s.error_message(), retry_after);
}

v1::MeshFormat format_by_name(const std::string& name, const char* field) {
  if (name.empty()) return v1::MESH_FORMAT_UNSPECIFIED;
  if (name == "obj") return v1::MESH_FORMAT_OBJ;
  if (name == "draco" || name == "drc") return v1::MESH_FORMAT_DRACO;
  if (name == "ply") return v1::MESH_FORMAT_PLY;
  if (name == "off") return v1::MESH_FORMAT_OFF;
  if (name == "stl") return v1::MESH_FORMAT_STL;
  if (name == "glb") return v1::MESH_FORMAT_GLB;
  if (name == "msh" || name == "gmsh") return v1::MESH_FORMAT_GMSH;
  if (name == "vtu") return v1::MESH_FORMAT_VTU;
  throw InvalidInput(std::string(field) + ": unknown format '" + name + "'");
}

}  // namespace

struct RemeshClient::Impl {
  std::shared_ptr<grpc::Channel> channel;
  std::unique_ptr<v1::Remesher::Stub> stub;
  std::unique_ptr<grpc::health::v1::Health::Stub> health;
};

RemeshClient::RemeshClient(ClientOptions options)
    : options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(4 << 20);
  args.SetMaxSendMessageSize(4 << 20);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIME_MS, 30000);
  args.SetInt(GRPC_ARG_KEEPALIVE_TIMEOUT_MS, 20000);
  if (options_.round_robin) args.SetLoadBalancingPolicyName("round_robin");
  std::shared_ptr<grpc::ChannelCredentials> creds;
  if (!options_.tls_root_pem.empty()) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options_.tls_root_pem;
    creds = grpc::SslCredentials(ssl);
    if (!options_.tls_target_name.empty())
      args.SetSslTargetNameOverride(options_.tls_target_name);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  impl_->channel = grpc::CreateCustomChannel(options_.server, creds, args);
  impl_->stub = v1::Remesher::NewStub(impl_->channel);
  impl_->health = grpc::health::v1::Health::NewStub(impl_->channel);
}

RemeshClient::~RemeshClient() = default;

namespace {

void prepare(grpc::ClientContext& ctx, const ClientOptions& o) {
  if (o.timeout_s > 0)
    ctx.set_deadline(std::chrono::system_clock::now() +
                     std::chrono::duration_cast<std::chrono::system_clock::duration>(
                         std::chrono::duration<double>(o.timeout_s)));
  if (!o.auth_token.empty()) ctx.AddMetadata("authorization", "Bearer " + o.auth_token);
}

bool retryable(const RemeshError& e) {
  if (e.code == static_cast<int>(grpc::StatusCode::UNAVAILABLE)) return true;
  // Only a full queue (it says when to retry); size limits are not retryable.
  return e.code == static_cast<int>(grpc::StatusCode::RESOURCE_EXHAUSTED) && e.retry_after_ms > 0;
}

/// One attempt: the whole stream. @throws RemeshError.
JobOutcome attempt(v1::Remesher::Stub& stub, const ClientOptions& o, const v1::JobSpec& spec,
                   const std::string& mesh, const ProgressCallback& progress,
                   const CancelToken* cancel) {
  grpc::ClientContext ctx;
  prepare(ctx, o);
  // A watcher turns the CancelToken into ctx.TryCancel() while the stream blocks.
  std::mutex mu;
  std::condition_variable cv;
  bool done = false;
  std::thread watcher;
  if (cancel) {
    watcher = std::thread([&] {
      std::unique_lock lock(mu);
      while (!done) {
        if (cancel->is_cancelled()) {
          ctx.TryCancel();
          return;
        }
        cv.wait_for(lock, std::chrono::milliseconds(20));
      }
    });
  }
  struct StopWatcher {
    std::mutex& mu;
    std::condition_variable& cv;
    bool& done;
    std::thread& t;
    ~StopWatcher() {
      {
        std::lock_guard lock(mu);
        done = true;
      }
      cv.notify_all();
      if (t.joinable()) t.join();
    }
  } stop_watcher{mu, cv, done, watcher};

  auto stream = stub.Remesh(&ctx);
  JobOutcome out;
  // Upload: spec, chunks, half-close. A failed Write means the server ended the stream
  // (e.g. it refused the job): stop sending and read the status.
  v1::RemeshRequest req;
  *req.mutable_spec() = spec;
  bool open = stream->Write(req);
  const size_t chunk = std::clamp<size_t>(o.chunk_bytes, 1, 1u << 20);
  for (size_t off = 0; open && off < mesh.size(); off += chunk) {
    req.Clear();
    req.set_mesh_chunk(mesh.substr(off, chunk));
    open = stream->Write(req);
  }
  if (open) stream->WritesDone();

  v1::RemeshEvent ev;
  uint64_t expected = 0;
  bool have_summary = false;
  std::exception_ptr callback_error;
  while (stream->Read(&ev)) {
    switch (ev.event_case()) {
      case v1::RemeshEvent::kAccepted:
        out.job_id = ev.accepted().job_id();
        out.queue_position = static_cast<int>(ev.accepted().queue_position());
        break;
      case v1::RemeshEvent::kMetrics: {
        out.history.push_back(convert::to_core(ev.metrics()));
        if (progress && !callback_error) {
          try {
            progress(out.history.back());
          } catch (...) {  // a throwing callback cancels the job
            callback_error = std::current_exception();
            ctx.TryCancel();
          }
        }
        break;
      }
      case v1::RemeshEvent::kResultHeader:
        out.result_format = std::string(convert::format_name(ev.result_header().format()));
        expected = ev.result_header().total_bytes();
        out.result.reserve(expected);
        break;
      case v1::RemeshEvent::kResultChunk:
        out.result += ev.result_chunk();
        break;
      case v1::RemeshEvent::kReportChunk:
        out.report += ev.report_chunk();
        break;
      case v1::RemeshEvent::kSummary: {
        const auto& s = ev.summary();
        out.summary = convert::to_core(s.metrics());
        for (const auto& t : s.timings()) out.timings.push_back(convert::to_core(t));
        out.warnings.assign(s.warnings().begin(), s.warnings().end());
        out.total_seconds = s.total_seconds();
        have_summary = true;
        break;
      }
      default: break;
    }
  }
  const grpc::Status status = stream->Finish();
  if (callback_error) std::rethrow_exception(callback_error);
  if (!status.ok()) {
    if (cancel && cancel->is_cancelled() && status.error_code() == grpc::StatusCode::CANCELLED)
      throw RemeshError(static_cast<int>(grpc::StatusCode::CANCELLED), "CANCELLED",
                        "cancelled by the client");
    throw error_from(status, &ctx);
  }
  if (!have_summary || out.result.size() != expected)
    throw RemeshError(static_cast<int>(grpc::StatusCode::DATA_LOSS), "DATA_LOSS",
                      "incomplete result: " + std::to_string(out.result.size()) + " of " +
                          std::to_string(expected) + " bytes, summary " +
                          (have_summary ? "received" : "missing"));
  out.peer = ctx.peer();
  return out;
}

}  // namespace

JobOutcome RemeshClient::submit(const Job& job, const ProgressCallback& progress,
                                const CancelToken* cancel) {
  v1::JobSpec spec;
  *spec.mutable_options() = convert::to_proto(job.options);
  spec.set_input_format(format_by_name(job.input_format, "input_format"));
  spec.set_output_format(format_by_name(job.output_format, "output_format"));
  spec.set_draco_quantization_bits(job.draco_bits);
  spec.set_time_limit_s(job.time_limit_s);
  spec.set_total_bytes(job.mesh.size());
  spec.set_client_tag(job.tag);
  spec.set_glb_uncompressed(job.glb_uncompressed);
  spec.set_report(job.report);

  std::mt19937 rng(std::random_device{}());
  int backoff = std::max(1, options_.backoff_ms);
  for (int attempt_no = 1;; ++attempt_no) {
    try {
      JobOutcome out = attempt(*impl_->stub, options_, spec, job.mesh, progress, cancel);
      out.attempts = attempt_no;
      return out;
    } catch (const RemeshError& e) {
      if (attempt_no > options_.retries || !retryable(e) || (cancel && cancel->is_cancelled()))
        throw;
      const int jitter = std::uniform_int_distribution<int>(0, backoff / 2)(rng);
      const int wait = std::max(e.retry_after_ms, std::min(backoff, options_.max_backoff_ms) + jitter);
      std::this_thread::sleep_for(std::chrono::milliseconds(wait));
      backoff = std::min(backoff * 2, options_.max_backoff_ms);
    }
  }
}

ServerInfo RemeshClient::info() {
  grpc::ClientContext ctx;
  prepare(ctx, options_);
  v1::GetServerInfoRequest req;
  v1::ServerInfo r;
  const grpc::Status s = impl_->stub->GetServerInfo(&ctx, req, &r);
  if (!s.ok()) throw error_from(s, &ctx);
  ServerInfo i;
  i.version = r.version();
  i.input_formats.assign(r.input_formats().begin(), r.input_formats().end());
  i.output_formats.assign(r.output_formats().begin(), r.output_formats().end());
  i.stages.assign(r.stages().begin(), r.stages().end());
  i.max_mesh_bytes = r.limits().max_mesh_bytes();
  i.max_vertices = r.limits().max_vertices();
  i.max_iterations = r.limits().max_iterations();
  i.job_time_limit_s = r.limits().job_time_limit_s();
  i.workers = r.workers();
  i.queue_capacity = r.queue_capacity();
  i.queue_depth = r.queue_depth();
  i.running_jobs = r.running_jobs();
  i.auth_required = r.auth_required();
  i.tls = r.tls();
  return i;
}

std::string RemeshClient::health(const std::string& service) {
  grpc::ClientContext ctx;
  prepare(ctx, options_);
  if (options_.timeout_s <= 0)
    ctx.set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
  grpc::health::v1::HealthCheckRequest req;
  req.set_service(service);
  grpc::health::v1::HealthCheckResponse r;
  const grpc::Status s = impl_->health->Check(&ctx, req, &r);
  if (s.error_code() == grpc::StatusCode::NOT_FOUND) return "SERVICE_UNKNOWN";
  if (!s.ok()) throw error_from(s, &ctx);
  return grpc::health::v1::HealthCheckResponse::ServingStatus_Name(r.status());
}

}  // namespace remesh::client

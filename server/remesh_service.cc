#include "server/remesh_service.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <optional>
#include <sstream>
#include <utility>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/io/mesh_peek.h"
#include "core/pipeline/stages.h"
#include "core/util/errors.h"
#include "core/util/json.h"
#include "server/job_spec.h"
#include "server/proto_convert.h"
#include "server/status.h"
#include "server/worker_process.h"


namespace remesh::server {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// Steady-clock time of a system-clock deadline (gRPC deadlines are system_clock).
std::optional<Clock::time_point> steady_deadline(std::chrono::system_clock::time_point d) {
  if (d == std::chrono::system_clock::time_point::max()) return std::nullopt;
  const auto left = d - std::chrono::system_clock::now();
  if (left > std::chrono::hours(24 * 365)) return std::nullopt;
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(left);
}

}  // namespace

// ---- the per-stream reactor ------------------------------------------------------------------

class RemesherService::Job final
    : public grpc::ServerBidiReactor<v1::RemeshRequest, v1::RemeshEvent> {
 public:
  Job(RemesherService* service, grpc::CallbackServerContext* ctx, std::string id)
      : service_(service), ctx_(ctx), id_(std::move(id)), created_(Clock::now()) {
    try {
      if (!service_->authorized(ctx_))
        throw RpcError(grpc::StatusCode::UNAUTHENTICATED,
                       "missing or bad bearer token (metadata 'authorization: Bearer <token>')");
      if (service_->draining_)
        throw RpcError(grpc::StatusCode::UNAVAILABLE, "server is shutting down; retry elsewhere");
      StartRead(&req_);
    } catch (...) {
      fail(to_status(std::current_exception()));
    }
  }

  void OnReadDone(bool ok) override {
    try {
      if (!ok) {
        if (ctx_->IsCancelled()) throw Cancelled("client cancelled during the upload");
        end_of_upload();
        return;
      }
      if (req_.has_spec()) {
        handle_spec(req_.spec());
      } else if (req_.payload_case() == v1::RemeshRequest::kMeshChunk) {
        handle_chunk(req_.mesh_chunk());
      } else {
        throw InvalidInput("stream: empty RemeshRequest (neither spec nor mesh_chunk)");
      }
      req_.Clear();
      StartRead(&req_);
    } catch (...) {
      fail(to_status(std::current_exception(), &token_, reason_.load()));
    }
  }

  void OnWriteDone(bool ok) override {
    {
      std::lock_guard lock(mu_);
      writing_ = false;
      if (!ok) {  // the stream is broken (client gone): drop what is left to send
        write_failed_ = true;
        out_.clear();
        streaming_result_ = false;
        summary_.reset();
      }
    }
    pump();
  }

  void OnCancel() override {
    client_cancelled_ = true;
    cancel(CancelReason::client);
  }

  void OnDone() override {
    service_->log(log_line());
    {
      std::lock_guard lock(service_->jobs_mu_);
      service_->jobs_.erase(this);
    }
    unref();
  }

  /// Cancels the job (any thread); the worker notices within one iteration.
  void cancel(CancelReason reason) {
    CancelReason expected = CancelReason::none;
    reason_.compare_exchange_strong(expected, reason);
    token_.cancel();
  }

 private:
  // -- upload (reactions only: one read outstanding, so no lock needed for these fields) --

  void handle_spec(const v1::JobSpec& spec) {
    if (have_spec_) throw InvalidInput("stream: JobSpec sent twice");
    have_spec_ = true;
    spec_ = spec;
    const auto& lim = service_->options_;
    plan_job(spec, lim.max_mesh_bytes, lim.max_iterations, plan_);
    scan_.emplace(plan_.input);
    if (!service_->pool_.has_room()) queue_full();  // refuse before the upload
    input_.reserve(spec.total_bytes());
  }

  void handle_chunk(const std::string& chunk) {
    if (!have_spec_) throw InvalidInput("stream: the first message must be a JobSpec");
    if (input_.size() + chunk.size() > spec_.total_bytes())
      throw InvalidInput("mesh_chunk: more bytes than JobSpec.total_bytes (" +
                         std::to_string(spec_.total_bytes()) + ") were sent");
    input_ += chunk;
    scan_->feed(chunk);  // the declared size, a message at a time (end_of_upload checks it)
  }

  void end_of_upload() {
    if (!have_spec_) throw InvalidInput("stream: closed before a JobSpec was sent");
    if (input_.size() != spec_.total_bytes())
      throw InvalidInput("mesh: received " + std::to_string(input_.size()) +
                         " bytes but JobSpec.total_bytes is " +
                         std::to_string(spec_.total_bytes()));
    if (service_->draining_)
      throw RpcError(grpc::StatusCode::UNAVAILABLE, "server is shutting down; retry elsewhere");
    // The upload is decoded by the job itself (run(): in its worker process, or on the pool
    // thread), not here: a reaction must stay fast, and a decoder that crashes must not take
    // the server with it. This reaction only checks the vertex count an OBJ or PLY declares,
    // scanned message by message as the chunks arrived (handle_chunk), so that a mesh over
    // max_vertices is refused at once instead of after waiting for a worker; then it queues.
    io::DecodeOptions limits;
    limits.max_vertices = service_->options_.max_vertices;
    scan_->check(limits);
    admitted_ = Clock::now();
    refs_.fetch_add(1);  // the worker's reference
    std::optional<int> position;
    {
      std::lock_guard lock(mu_);
      position = service_->pool_.try_submit([this] { run(); });
      if (position) {
        v1::RemeshEvent ev;
        ev.mutable_accepted()->set_job_id(id_);
        ev.mutable_accepted()->set_queue_position(static_cast<uint32_t>(*position));
        out_.push_back(std::move(ev));
      }
    }
    if (!position) {
      refs_.fetch_sub(1);
      queue_full();
    }
    pump();
  }

  [[noreturn]] void queue_full() {
    retry_after_ = true;
    const auto& o = service_->options_;
    throw RpcError(grpc::StatusCode::RESOURCE_EXHAUSTED,
                   "queue full: " + std::to_string(o.workers) + " workers busy and " +
                       std::to_string(o.max_queue) + " jobs waiting; retry after " +
                       std::to_string(o.retry_after_ms) + " ms");
  }

  // -- the job (a worker thread) --

  void run() {
    struct Release {
      Job* job;
      ~Release() { job->unref(); }
    } release{this};
    started_ = Clock::now();
    try {
      if (token_.is_cancelled()) throw Cancelled("cancelled while queued");
      const auto& lim = service_->options_;
      std::optional<Clock::time_point> deadline;
      auto limit = [&](double s) {
        if (s <= 0) return;
        const auto d = started_ + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(s));
        if (!deadline || d < *deadline) deadline = d;
      };
      limit(lim.job_time_limit_s);
      limit(spec_.time_limit_s());
      if (const auto c = steady_deadline(ctx_->deadline()); c && (!deadline || *c < *deadline))
        deadline = c;
      if (deadline) token_.set_deadline(*deadline);

      JobOutput out = execute();
      out.summary.mutable_summary()->set_queue_seconds(seconds_between(admitted_, started_));
      out.summary.mutable_summary()->set_total_seconds(seconds_between(admitted_, Clock::now()));
      const auto& h = out.header.result_header();
      vertices_out_ = h.vertices();
      faces_out_ = h.faces();
      output_bytes_ = out.result.size();
      finished_run_ = Clock::now();
      succeed(std::move(out.result), std::move(out.report), std::move(out.header),
              std::move(out.summary));
    } catch (...) {
      finished_run_ = Clock::now();
      fail(to_status(std::current_exception(), &token_, reason_.load()));
    }
  }

  /// The job proper: in a worker process (ServiceOptions::worker_binary), else on this thread.
  JobOutput execute() {
    const auto& o = service_->options_;
    auto count_stage = [this](const std::string& stage) {
      if (stages_.empty() || stages_.back().first != stage) stages_.emplace_back(stage, 0);
      ++stages_.back().second;
    };
    auto decoded = [this](int64_t vertices, int64_t faces) {
      vertices_in_ = vertices;
      faces_in_ = faces;
    };
    if (service_->starter_) {
      auto relay = [&](v1::RemeshEvent ev) {
        count_stage(ev.metrics().stage());
        emit(std::move(ev));
      };
      return run_in_worker(*service_->starter_, spec_, std::move(input_), relay, decoded, token_);
    }
    JobHooks hooks;
    hooks.decoded = decoded;
    hooks.runner = o.runner;
    hooks.progress = [&](const pipeline::IterationMetrics& m) {
      v1::RemeshEvent ev;
      *ev.mutable_metrics() = convert::to_proto(m);
      emit(std::move(ev));
      count_stage(m.stage);
      if (token_.is_cancelled())
        throw Cancelled("stopped after " + m.stage + " iteration " + std::to_string(m.iteration));
    };
    return execute_job(spec_, plan_, std::move(input_), o.max_vertices, hooks, &token_);
  }
  // -- the write side (any thread) --

  void emit(v1::RemeshEvent ev) {
    {
      std::lock_guard lock(mu_);
      if (write_failed_) return;
      out_.push_back(std::move(ev));
    }
    pump();
  }

  void succeed(std::string result, std::string report, v1::RemeshEvent header,
               v1::RemeshEvent summary) {
    {
      std::lock_guard lock(mu_);
      if (final_) return;
      final_ = grpc::Status::OK;
      if (!write_failed_) {
        out_.push_back(std::move(header));
        result_ = std::move(result);
        result_off_ = 0;
        report_ = std::move(report);
        report_off_ = 0;
        streaming_result_ = true;
        summary_ = std::move(summary);
      }
    }
    pump();
  }

  void fail(const grpc::Status& status) {
    {
      std::lock_guard lock(mu_);
      if (final_) return;
      final_ = status;
      if (retry_after_)
        ctx_->AddTrailingMetadata("retry-after-ms",
                                  std::to_string(service_->options_.retry_after_ms));
    }
    pump();
  }

  /// Starts the next write, or Finish once everything is written; one write at a time.
  void pump() {
    bool write = false, finish = false;
    grpc::Status status;
    {
      std::lock_guard lock(mu_);
      if (writing_ || finished_) return;
      if (!write_failed_ && next_event_locked()) {
        writing_ = write = true;
      } else if (final_) {
        finished_ = finish = true;
        status = *final_;
      }
    }
    if (write) StartWrite(&cur_);
    if (finish) Finish(status);
  }

  bool next_event_locked() {
    if (!out_.empty()) {
      cur_ = std::move(out_.front());
      out_.pop_front();
      return true;
    }
    if (streaming_result_) {
      // The result bytes, then the report's, in chunks of result_chunk_bytes.
      const auto chunk = [this](const std::string& bytes, size_t& off) -> std::string {
        const size_t n = std::min(service_->options_.result_chunk_bytes, bytes.size() - off);
        cur_.Clear();
        off += n;
        return bytes.substr(off - n, n);
      };
      if (result_off_ < result_.size()) {
        cur_.set_result_chunk(chunk(result_, result_off_));
        return true;
      }
      if (report_off_ < report_.size()) {
        cur_.set_report_chunk(chunk(report_, report_off_));
        return true;
      }
      streaming_result_ = false;
      std::string().swap(result_);
      std::string().swap(report_);
    }
    if (summary_) {
      cur_ = std::move(*summary_);
      summary_.reset();
      return true;
    }
    return false;
  }

  void unref() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }

  std::string log_line() {
    std::lock_guard lock(mu_);
    const auto now = Clock::now();
    grpc::Status st = final_.value_or(grpc::Status(grpc::StatusCode::UNKNOWN, "no status"));
    // A job that succeeded but whose stream broke never delivered its result: not "OK".
    if (st.ok() && (write_failed_ || client_cancelled_))
      st = grpc::Status(grpc::StatusCode::CANCELLED,
                        "result not delivered: the client cancelled or disconnected during the "
                        "download");
    std::ostringstream o;
    o << "{\"event\":\"job\",\"id\":" << json_quote(id_) << ",\"peer\":" << json_quote(ctx_->peer())
      << ",\"tag\":" << json_quote(spec_.client_tag())
      << ",\"input_format\":\"" << convert::format_name(spec_.input_format()) << "\""
      << ",\"output_format\":\"" << convert::format_name(plan_.output) << "\""
      << ",\"input_bytes\":" << spec_.total_bytes() << ",\"output_bytes\":" << output_bytes_
      << ",\"vertices_in\":" << vertices_in_ << ",\"faces_in\":" << faces_in_
      << ",\"vertices_out\":" << vertices_out_ << ",\"faces_out\":" << faces_out_
      << ",\"stages\":\"";
    for (size_t i = 0; i < stages_.size(); ++i)
      o << (i ? "," : "") << stages_[i].first << ":" << stages_[i].second;
    o << "\"";
    if (admitted_ != Clock::time_point{} && started_ != Clock::time_point{})
      o << ",\"queue_s\":" << seconds_between(admitted_, started_);
    if (started_ != Clock::time_point{} && finished_run_ != Clock::time_point{})
      o << ",\"run_s\":" << seconds_between(started_, finished_run_);
    o << ",\"duration_s\":" << seconds_between(created_, now)
      << ",\"status\":\"" << code_name(st.error_code()) << "\"";
    if (!st.ok()) o << ",\"message\":" << json_quote(st.error_message());
    o << "}";
    return o.str();
  }

  RemesherService* const service_;
  grpc::CallbackServerContext* const ctx_;
  const std::string id_;
  const Clock::time_point created_;
  std::atomic<int> refs_{1};  // gRPC's (released in OnDone) + the worker's while queued/running
  CancelToken token_;
  std::atomic<CancelReason> reason_{CancelReason::none};
  std::atomic<bool> client_cancelled_{false};  // OnCancel ran (client cancel or disconnect)

  // Upload state: touched by the read reactions, then by the worker (after admission).
  v1::RemeshRequest req_;
  bool have_spec_ = false;
  bool retry_after_ = false;
  v1::JobSpec spec_;
  JobPlan plan_;  // the checked JobSpec (formats, options)
  std::string input_;  // the upload, handed to the job (decoded there)
  std::optional<io::DeclaredSizeScan> scan_;  // what the upload declares (set with the spec)

  // Statistics for the log line (written by the worker before succeed/fail, read under mu_).
  Clock::time_point admitted_{}, started_{}, finished_run_{};
  int64_t vertices_in_ = 0, faces_in_ = 0, vertices_out_ = 0, faces_out_ = 0;
  uint64_t output_bytes_ = 0;
  std::vector<std::pair<std::string, int>> stages_;

  // Write side.
  std::mutex mu_;
  std::deque<v1::RemeshEvent> out_;
  v1::RemeshEvent cur_;
  bool writing_ = false, write_failed_ = false, finished_ = false;
  std::string result_;
  size_t result_off_ = 0;
  std::string report_;  // JobSpec.report: streamed after the result
  size_t report_off_ = 0;
  bool streaming_result_ = false;
  std::optional<v1::RemeshEvent> summary_;
  std::optional<grpc::Status> final_;
};

// ---- the service -------------------------------------------------------------------------------

RemesherService::RemesherService(ServiceOptions options)
    : options_(std::move(options)), pool_(options_.workers, options_.max_queue) {
  options_.workers = pool_.workers();
  if (!options_.worker_binary.empty()) {
    WorkerLaunch launch;
    launch.binary = options_.worker_binary;
    launch.max_vertices = options_.max_vertices;
    launch.max_iterations = options_.max_iterations;
    launch.max_mesh_bytes = options_.max_mesh_bytes;
    launch.memory_limit_bytes = options_.job_memory_limit_bytes;
    launch.fault_hooks = options_.test_fault_hooks;
    starter_ = std::make_unique<WorkerStarter>(std::move(launch), options_.workers);
  }
}

RemesherService::~RemesherService() { pool_.stop(); }

grpc::ServerBidiReactor<v1::RemeshRequest, v1::RemeshEvent>* RemesherService::Remesh(
    grpc::CallbackServerContext* context) {
  char id[32];
  std::snprintf(id, sizeof id, "job-%06llu",
                static_cast<unsigned long long>(next_job_.fetch_add(1)));
  // Register before the constructor runs: it may already Finish (auth, draining).
  std::lock_guard lock(jobs_mu_);
  auto* job = new Job(this, context, id);
  jobs_.insert(job);
  return job;
}

grpc::ServerUnaryReactor* RemesherService::GetServerInfo(grpc::CallbackServerContext* context,
                                                         const v1::GetServerInfoRequest*,
                                                         v1::ServerInfo* r) {
  auto* reactor = context->DefaultReactor();
  if (!authorized(context)) {
    reactor->Finish(to_status(std::make_exception_ptr(
        RpcError(grpc::StatusCode::UNAUTHENTICATED, "missing or bad bearer token"))));
    return reactor;
  }
  r->set_version(REMESH_VERSION);
  for (const auto& f : input_format_names()) r->add_input_formats(f);
  for (const auto& f : output_format_names()) r->add_output_formats(f);
  auto* l = r->mutable_limits();
  l->set_max_mesh_bytes(options_.max_mesh_bytes);
  l->set_max_vertices(options_.max_vertices);
  l->set_max_iterations(options_.max_iterations);
  l->set_job_time_limit_s(options_.job_time_limit_s);
  l->set_max_message_bytes(options_.max_message_bytes);
  l->set_max_streams(options_.max_streams);
  r->set_workers(pool_.workers());
  r->set_queue_capacity(pool_.capacity());
  r->set_queue_depth(pool_.queue_depth());
  r->set_running_jobs(pool_.running());
  for (const auto& s : pipeline::stage_names()) r->add_stages(s);
  r->set_auth_required(!options_.auth_token.empty());
  r->set_tls(options_.tls);
  reactor->Finish(grpc::Status::OK);
  return reactor;
}

bool RemesherService::wait_idle(std::chrono::steady_clock::time_point deadline) const {
  return pool_.wait_idle(deadline);
}

void RemesherService::cancel_all() {
  std::lock_guard lock(jobs_mu_);
  for (Job* j : jobs_) j->cancel(CancelReason::shutdown);
}

bool RemesherService::authorized(const grpc::CallbackServerContext* context) const {
  if (options_.auth_token.empty()) return true;
  const std::string expected = "Bearer " + options_.auth_token;
  const auto& md = context->client_metadata();
  const auto range = md.equal_range("authorization");
  for (auto it = range.first; it != range.second; ++it) {
    const std::string_view got(it->second.data(), it->second.size());
    if (got.size() != expected.size()) continue;
    unsigned char diff = 0;  // constant-time compare
    for (size_t i = 0; i < got.size(); ++i)
      diff |= static_cast<unsigned char>(got[i] ^ expected[i]);
    if (diff == 0) return true;
  }
  return false;
}

void RemesherService::log(const std::string& line) const {
  if (options_.log) {
    options_.log(line);
  } else {
    std::cerr << line << std::endl;
  }
}

}  // namespace remesh::server

// remesh-worker: runs one job for remesh-server in a process of its own (worker_process.h has
// the frames on descriptor 3). It limits its own address space first (--memory-limit bytes),
// asks to be killed with its parent, reads the JobSpec and the mesh, and runs execute_job:
// the same decode, pipeline and encode as an in-process job. Not meant to be run by hand.
//
// Test-only fault hooks (only with --fault-hooks, which remesh-server passes when started with
// --enable-test-faults): a JobSpec.client_tag of "fault:segv" dies of SIGSEGV, "fault:abort"
// aborts, "fault:hang" sleeps without end, "fault:alloc" allocates until the memory limit
// stops it.
#include <signal.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <thread>
#include <vector>

#include <OpenMesh/Core/System/omstream.hh>

#include "core/util/allocator.h"
#include "core/util/errors.h"
#include "server/job_exec.h"
#include "server/proto_convert.h"
#include "server/status.h"
#include "server/worker_process.h"

namespace {

using remesh::server::worker_wire::write_frame;
constexpr int kChannel = 3;

struct Args {
  int64_t max_vertices = 0;
  int max_iterations = 1000;
  uint64_t max_mesh_bytes = 0;
  uint64_t memory_limit = 0;
  bool fault_hooks = false;
  int64_t parent = 0;  ///< the server's pid (it may be 1, as PID 1 of a container)
};

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--fault-hooks") {
      a.fault_hooks = true;
      continue;
    }
    if (i + 1 >= argc) throw std::invalid_argument("missing value after " + k);
    const std::string v = argv[++i];
    if (k == "--max-vertices") a.max_vertices = std::stoll(v);
    else if (k == "--max-iterations") a.max_iterations = std::stoi(v);
    else if (k == "--max-mesh-bytes") a.max_mesh_bytes = std::stoull(v);
    else if (k == "--memory-limit") a.memory_limit = std::stoull(v);
    else if (k == "--parent") a.parent = std::stoll(v);
    else throw std::invalid_argument("unknown flag " + k);
  }
  return a;
}

void send(char type, const std::string& bytes) {
  if (!write_frame(kChannel, type, bytes)) std::_Exit(3);  // the server is gone
}

void send_event(char type, const remesh::v1::RemeshEvent& ev) {
  std::string bytes;
  ev.SerializeToString(&bytes);
  send(type, bytes);
}

void send_failure(const grpc::Status& st) {
  std::string bytes(4, '\0');
  const auto code = static_cast<uint32_t>(st.error_code());
  std::memcpy(bytes.data(), &code, 4);
  bytes += st.error_message();
  send('S', bytes);
}

void run_fault_hook(const std::string& tag, const Args& args) {
  if (tag == "fault:segv") {
    ::signal(SIGSEGV, SIG_DFL);  // past any sanitizer's handler: a plain crash
    ::raise(SIGSEGV);
  } else if (tag == "fault:abort") {
    std::abort();
  } else if (tag == "fault:hang") {
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
  } else if (tag == "fault:alloc") {
    if (args.memory_limit == 0)
      throw remesh::InvalidInput("fault:alloc needs a job memory limit");
    std::vector<std::unique_ptr<char[]>> blocks;
    for (;;) {
      blocks.emplace_back(new char[64u << 20]);
      std::memset(blocks.back().get(), 1, 64u << 20);
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  ::prctl(PR_SET_PDEATHSIG, SIGKILL);
  Args args;
  try {
    args = parse_args(argc, argv);
  } catch (const std::exception& e) {
    std::cerr << "remesh-worker: " << e.what() << std::endl;
    return 2;
  }
  if (args.parent > 0 && ::getppid() != args.parent) return 4;  // the server died before we asked
  if (args.memory_limit > 0) {
    const rlimit lim{args.memory_limit, args.memory_limit};
    if (::setrlimit(RLIMIT_AS, &lim) != 0) {
      std::cerr << "remesh-worker: setrlimit(RLIMIT_AS): " << std::strerror(errno) << std::endl;
      return 2;
    }
  }
  // Without it a small job was about 25 % slower here than on a long-running server's thread.
  remesh::keep_freed_memory_for_reuse();
  omlog().disable();
  omout().disable();
  omerr().disable();

  // Loaded and waiting: the job arrives when a pool thread takes this worker.
  auto deadline_frame = remesh::server::worker_wire::read_frame(kChannel);
  if (!deadline_frame) return 0;  // the server stopped without using this worker
  remesh::CancelToken token;
  bool linger = false;  // test fault: the worker stays after its answer instead of exiting
  try {
    auto spec_frame = remesh::server::worker_wire::read_frame(kChannel);
    auto mesh_frame = remesh::server::worker_wire::read_frame(kChannel);
    if (deadline_frame->type != 'T' || deadline_frame->payload.size() != 8 || !spec_frame ||
        spec_frame->type != 'J' || !mesh_frame || mesh_frame->type != 'M') {
      std::cerr << "remesh-worker: no job on descriptor 3" << std::endl;
      return 2;
    }
    int64_t deadline_ms = 0;
    std::memcpy(&deadline_ms, deadline_frame->payload.data(), 8);
    if (deadline_ms > 0)
      token.set_deadline(std::chrono::steady_clock::now() + std::chrono::milliseconds(deadline_ms));
    remesh::v1::JobSpec spec;
    if (!spec.ParseFromString(spec_frame->payload)) throw remesh::InvalidInput("JobSpec: unreadable");
    std::string().swap(spec_frame->payload);
    if (args.fault_hooks) run_fault_hook(spec.client_tag(), args);
    linger = args.fault_hooks && spec.client_tag() == "fault:linger";

    remesh::server::JobPlan plan;
    remesh::server::plan_job(spec, args.max_mesh_bytes, args.max_iterations, plan);
    remesh::server::JobHooks hooks;
    hooks.decoded = [](int64_t vertices, int64_t faces) {
      std::string bytes(16, '\0');
      std::memcpy(bytes.data(), &vertices, 8);
      std::memcpy(bytes.data() + 8, &faces, 8);
      send('D', bytes);
    };
    hooks.progress = [](const remesh::pipeline::IterationMetrics& m) {
      remesh::v1::RemeshEvent ev;
      *ev.mutable_metrics() = remesh::convert::to_proto(m);
      send_event('E', ev);
    };
    remesh::server::JobOutput out = remesh::server::execute_job(
        spec, std::move(plan), std::move(mesh_frame->payload), args.max_vertices, hooks, &token);
    send_event('H', out.header);
    send('R', out.result);
    if (!out.report.empty()) send('P', out.report);
    send_event('Z', out.summary);
  } catch (const std::bad_alloc&) {
    send_failure(grpc::Status(
        grpc::StatusCode::RESOURCE_EXHAUSTED,
        args.memory_limit > 0
            ? "job memory limit exceeded: the job needed more than the server's limit of " +
                  std::to_string(args.memory_limit >> 20) + " MiB (--job-memory-limit)"
            : std::string("out of memory")));
  } catch (...) {
    send_failure(remesh::server::to_status(std::current_exception(), &token));
  }
  while (linger) std::this_thread::sleep_for(std::chrono::hours(1));
  return 0;
}

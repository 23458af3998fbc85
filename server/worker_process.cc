#include "server/worker_process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "core/util/errors.h"
#include "server/status.h"

extern char** environ;

namespace remesh::server {
namespace {

using Clock = std::chrono::steady_clock;
constexpr auto kKillGrace = std::chrono::seconds(2);  // past the deadline, before SIGKILL
constexpr size_t kHeader = 9;                         // type byte + uint64 length
constexpr uint64_t kMaxFrame = uint64_t{1} << 36;     // 64 GiB: a corrupt length, not data
constexpr size_t kStderrTail = 4096;

/// Owns a file descriptor.
struct Fd {
  int fd = -1;
  Fd() = default;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  void reset() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

std::string frame_header(char type, uint64_t size) {
  std::string h(kHeader, '\0');
  h[0] = type;
  std::memcpy(h.data() + 1, &size, 8);  // little-endian on every target we build for
  return h;
}

uint64_t read_u64(const char* p) {
  uint64_t v = 0;
  std::memcpy(&v, p, 8);
  return v;
}

std::string signal_text(int sig) {
  const char* abbrev = sigabbrev_np(sig);
  return std::to_string(sig) + " (" + (abbrev ? std::string("SIG") + abbrev : "unknown") + ")";
}

/// Moves `fd` above the standard descriptors and 3 (the worker's channel), close-on-exec.
int high_fd(int fd) {
  if (fd > 3) return fd;
  const int moved = ::fcntl(fd, F_DUPFD_CLOEXEC, 4);
  ::close(fd);
  if (moved < 0) throw std::runtime_error("worker: fcntl: " + std::string(std::strerror(errno)));
  return moved;
}

/// A spawned worker: killed and reaped when destroyed (unless it already exited).
class Child {
 public:
  Child(const std::vector<std::string>& argv, int channel, int err) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, err, 1);
    posix_spawn_file_actions_adddup2(&fa, err, 2);
    posix_spawn_file_actions_adddup2(&fa, channel, 3);
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none, all;
    sigemptyset(&none);
    sigfillset(&all);
    posix_spawnattr_setsigmask(&attr, &none);  // the server blocks SIGTERM/SIGINT in its threads
    posix_spawnattr_setsigdefault(&attr, &all);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    // Every symbol bound at start, while the worker waits for its job, not during it.
    std::vector<char*> env;
    std::string bind_now = "LD_BIND_NOW=1";
    for (char** e = environ; *e; ++e)
      if (std::strncmp(*e, "LD_BIND_NOW=", 12) != 0) env.push_back(*e);
    env.push_back(bind_now.data());
    env.push_back(nullptr);
    const int rc = posix_spawn(&pid_, argv[0].c_str(), &fa, &attr, args.data(), env.data());
    posix_spawn_file_actions_destroy(&fa);
    posix_spawnattr_destroy(&attr);
    if (rc != 0)
      throw RpcError(grpc::StatusCode::INTERNAL,
                     "cannot start the worker process " + argv[0] + ": " + std::strerror(rc));
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (pid_ > 0) {
      kill();
      wait();
    }
  }
  void kill() {
    if (pid_ > 0 && !reaped_) ::kill(pid_, SIGKILL);
    killed_ = true;
  }
  bool killed() const { return killed_; }
  /// Non-blocking reap; true once the child is gone.
  bool try_wait() {
    if (reaped_) return true;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_ || (r < 0 && errno == ECHILD)) {
      reaped_ = true;
      status_ = st;
    }
    return reaped_;
  }
  void wait() {
    while (!reaped_) {
      int st = 0;
      const pid_t r = ::waitpid(pid_, &st, 0);
      if (r == pid_ || (r < 0 && errno != EINTR)) {
        reaped_ = true;
        status_ = st;
      }
    }
  }
  int status() const { return status_; }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false, killed_ = false;
  int status_ = 0;
};

}  // namespace

/// A started worker and the server's ends of its channel and stderr.
struct StartedWorker {
  Fd channel, err;
  std::unique_ptr<Child> child;
};

namespace {

std::unique_ptr<StartedWorker> spawn_worker(const WorkerLaunch& launch) {
  std::vector<std::string> argv{launch.binary,
                                "--max-vertices", std::to_string(launch.max_vertices),
                                "--max-iterations", std::to_string(launch.max_iterations),
                                "--max-mesh-bytes", std::to_string(launch.max_mesh_bytes),
                                "--memory-limit", std::to_string(launch.memory_limit_bytes),
                                "--parent", std::to_string(::getpid())};
  if (launch.fault_hooks) argv.emplace_back("--fault-hooks");
  int sv[2], ep[2];
  if (::socketpair(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0, sv) != 0)
    throw RpcError(grpc::StatusCode::INTERNAL,
                   std::string("worker: cannot make its channel: ") + std::strerror(errno));
  auto w = std::make_unique<StartedWorker>();
  w->channel.fd = sv[0];
  Fd theirs(high_fd(sv[1]));
  if (::pipe2(ep, O_CLOEXEC) != 0)
    throw RpcError(grpc::StatusCode::INTERNAL,
                   std::string("worker: cannot make its stderr pipe: ") + std::strerror(errno));
  w->err.fd = ep[0];
  Fd err_write(high_fd(ep[1]));
  w->child = std::make_unique<Child>(argv, theirs.fd, err_write.fd);
  ::fcntl(w->err.fd, F_SETFL, O_NONBLOCK);
  return w;
}

/// The server's side of one worker: writes the job, reads frames, keeps the stderr tail.
class Supervisor {
 public:
  Supervisor(Child& child, int channel, int err, const CancelToken& cancel)
      : child_(child), channel_(channel), err_(err), cancel_(cancel) {}

  /// Sends `parts` (all of them, in order); false when the worker closed its end first.
  bool send(const std::vector<std::string_view>& parts) {
    for (std::string_view p : parts) {
      while (!p.empty()) {
        if (!wait_for(POLLOUT)) return false;
        const ssize_t n = ::send(channel_, p.data(), p.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
        if (n < 0) {
          if (errno == EAGAIN || errno == EINTR) continue;
          return false;  // EPIPE / ECONNRESET: the worker is gone
        }
        p.remove_prefix(static_cast<size_t>(n));
      }
    }
    return true;
  }

  /// The next frame, or nullopt at the end of the stream (or when the worker was killed).
  std::optional<worker_wire::Frame> next() {
    for (;;) {
      if (in_.size() >= kHeader) {
        const uint64_t n = read_u64(in_.data() + 1);
        if (n > kMaxFrame) {
          child_.kill();
          throw RpcError(grpc::StatusCode::INTERNAL, "worker process sent a corrupt frame");
        }
        if (in_.size() - kHeader >= n) {
          worker_wire::Frame f{in_[0], in_.substr(kHeader, n)};
          in_.erase(0, kHeader + n);
          return f;
        }
      }
      if (eof_ || !wait_for(POLLIN)) return std::nullopt;
      char buf[1 << 16];
      const ssize_t n = ::recv(channel_, buf, sizeof buf, MSG_DONTWAIT);
      if (n > 0) in_.append(buf, static_cast<size_t>(n));
      else if (n == 0 || (errno != EAGAIN && errno != EINTR)) eof_ = true;
    }
  }

  /// Drains what is left of stderr (after the worker exited).
  void drain_stderr() {
    while (err_open_ && read_stderr()) {
    }
  }
  /// The last line the worker wrote on stderr ("" when none).
  std::string last_words() const {
    std::string t = err_tail_;
    while (!t.empty() && (t.back() == '\n' || t.back() == '\r')) t.pop_back();
    const auto nl = t.find_last_of('\n');
    if (nl != std::string::npos) t = t.substr(nl + 1);
    return t.size() > 300 ? t.substr(t.size() - 300) : t;
  }

 private:
  /// Waits until the channel is ready for `events`, relaying stderr and enforcing the
  /// cancel token (kill at once) and the deadline (kill after the grace). False once the
  /// worker was killed or the channel broke.
  bool wait_for(short events) {
    for (;;) {
      if (cancel_.cancel_requested()) {
        child_.kill();
        return false;
      }
      if (const auto d = cancel_.deadline(); d && Clock::now() > *d + kKillGrace) {
        child_.kill();
        return false;
      }
      pollfd fds[2] = {{channel_, events, 0}, {err_open_ ? err_ : -1, POLLIN, 0}};
      const int r = ::poll(fds, 2, 100);
      if (r < 0 && errno != EINTR) return false;
      if (r <= 0) continue;
      if (fds[1].revents) read_stderr();
      if (fds[0].revents & events) return true;
      if (fds[0].revents & (POLLHUP | POLLERR | POLLNVAL)) {
        if (events == POLLIN) return true;  // recv reads the rest, then 0
        return false;
      }
    }
  }

  bool read_stderr() {
    char buf[4096];
    const ssize_t n = ::read(err_, buf, sizeof buf);
    if (n <= 0) {
      if (n == 0 || (errno != EAGAIN && errno != EINTR)) err_open_ = false;
      return false;
    }
    // The worker's own diagnostics (sanitizer reports among them) go to the server's stderr.
    std::cerr.write(buf, n).flush();
    err_tail_.append(buf, static_cast<size_t>(n));
    if (err_tail_.size() > kStderrTail) err_tail_.erase(0, err_tail_.size() - kStderrTail);
    return true;
  }

  Child& child_;
  const int channel_, err_;
  const CancelToken& cancel_;
  std::string in_;
  bool eof_ = false;
  bool err_open_ = true;
  std::string err_tail_;
};

v1::RemeshEvent parse_event(const std::string& bytes, const char* what) {
  v1::RemeshEvent ev;
  if (!ev.ParseFromString(bytes))
    throw RpcError(grpc::StatusCode::INTERNAL,
                   std::string("worker process sent an unreadable ") + what + " event");
  return ev;
}

}  // namespace

namespace worker_wire {

bool write_frame(int fd, char type, std::string_view payload) {
  const std::string header = frame_header(type, payload.size());
  for (std::string_view p : {std::string_view(header), payload}) {
    while (!p.empty()) {
      const ssize_t n = ::send(fd, p.data(), p.size(), MSG_NOSIGNAL);
      if (n < 0) {
        if (errno == EINTR) continue;
        return false;
      }
      p.remove_prefix(static_cast<size_t>(n));
    }
  }
  return true;
}

std::optional<Frame> read_frame(int fd) {
  auto read_exactly = [fd](char* p, size_t n) {
    while (n > 0) {
      const ssize_t r = ::read(fd, p, n);
      if (r < 0 && errno == EINTR) continue;
      if (r <= 0) return false;
      p += r;
      n -= static_cast<size_t>(r);
    }
    return true;
  };
  char header[kHeader];
  if (!read_exactly(header, kHeader)) return std::nullopt;
  const uint64_t n = read_u64(header + 1);
  if (n > kMaxFrame) return std::nullopt;
  Frame f{header[0], std::string(n, '\0')};
  if (!read_exactly(f.payload.data(), n)) return std::nullopt;
  return f;
}

}  // namespace worker_wire

std::string default_worker_binary() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "remesh-worker";
  return (self.parent_path() / "remesh-worker").string();
}

WorkerStarter::WorkerStarter(WorkerLaunch launch, int warm)
    : launch_(std::move(launch)), warm_(std::max(0, warm)) {
  std::lock_guard lock(mu_);
  while (static_cast<int>(waiting_.size()) < warm_) waiting_.push_back(spawn_worker(launch_));
}

WorkerStarter::~WorkerStarter() = default;

std::unique_ptr<StartedWorker> WorkerStarter::take() {
  std::unique_ptr<StartedWorker> w;
  {
    std::lock_guard lock(mu_);
    // A waiting worker that has exited (killed while idle) is replaced, not used.
    while (!waiting_.empty() && !w) {
      w = std::move(waiting_.back());
      waiting_.pop_back();
      if (w->child->try_wait()) w.reset();
    }
  }
  return w ? std::move(w) : spawn_worker(launch_);
}

void WorkerStarter::replenish() {
  {
    std::lock_guard lock(mu_);
    if (static_cast<int>(waiting_.size()) >= warm_) return;
  }
  std::unique_ptr<StartedWorker> next = spawn_worker(launch_);
  std::lock_guard lock(mu_);
  if (static_cast<int>(waiting_.size()) < warm_) waiting_.push_back(std::move(next));
}

JobOutput run_in_worker(WorkerStarter& starter, const v1::JobSpec& spec, std::string input,
                        const std::function<void(v1::RemeshEvent)>& on_metrics,
                        const std::function<void(int64_t, int64_t)>& on_decoded,
                        const CancelToken& cancel) {
  const std::unique_ptr<StartedWorker> worker = starter.take();
  // The next job's worker starts once this one is done, so that its start-up does not take
  // CPU from this job.
  struct Replenish {
    WorkerStarter& s;
    ~Replenish() {
      try {
        s.replenish();
      } catch (...) {  // no process now: the next job starts its own (and reports why not)
      }
    }
  } replenish{starter};
  Child& child = *worker->child;
  Supervisor sup(child, worker->channel.fd, worker->err.fd, cancel);

  int64_t deadline_ms = 0;
  if (const auto d = cancel.deadline())
    deadline_ms = std::max<int64_t>(
        1, std::chrono::duration_cast<std::chrono::milliseconds>(*d - Clock::now()).count());
  std::string deadline(8, '\0');
  std::memcpy(deadline.data(), &deadline_ms, 8);
  std::string spec_bytes;
  spec.SerializeToString(&spec_bytes);
  const std::string h0 = frame_header('T', 8), h1 = frame_header('J', spec_bytes.size()),
                    h2 = frame_header('M', input.size());
  sup.send({h0, deadline, h1, spec_bytes, h2, input});
  std::string().swap(input);

  JobOutput out;
  bool have_header = false, have_summary = false;
  std::optional<grpc::Status> failure;
  // The answer is complete at its summary or its failure status, the worker's last frame.
  auto complete = [&] { return failure.has_value() || (have_header && have_summary); };
  while (!complete()) {
    auto f = sup.next();
    if (!f) break;
    switch (f->type) {
      case 'D': {
        if (f->payload.size() != 16) break;
        if (on_decoded)
          on_decoded(static_cast<int64_t>(read_u64(f->payload.data())),
                     static_cast<int64_t>(read_u64(f->payload.data() + 8)));
        break;
      }
      case 'E':
        on_metrics(parse_event(f->payload, "metrics"));
        break;
      case 'H':
        out.header = parse_event(f->payload, "result header");
        have_header = true;
        break;
      case 'R': out.result = std::move(f->payload); break;
      case 'P': out.report = std::move(f->payload); break;
      case 'Z':
        out.summary = parse_event(f->payload, "summary");
        have_summary = true;
        break;
      case 'S': {
        uint32_t code = static_cast<uint32_t>(grpc::StatusCode::INTERNAL);
        if (f->payload.size() >= 4) std::memcpy(&code, f->payload.data(), 4);
        if (code == 0 || code > 16) code = static_cast<uint32_t>(grpc::StatusCode::INTERNAL);
        failure = grpc::Status(static_cast<grpc::StatusCode>(code),
                               f->payload.size() >= 4 ? f->payload.substr(4) : "");
        break;
      }
      default:
        child.kill();
        throw RpcError(grpc::StatusCode::INTERNAL, "worker process sent an unknown frame");
    }
  }
  // End of the answer or of the stream: the worker exits (or was killed). It is reaped within
  // the deadline's grace, and within the same grace after a complete answer (a worker that
  // lingers at exit costs a pool thread 2 s at most, and its answer is kept).
  const auto answered = Clock::now();
  const bool done = complete();
  while (!child.try_wait()) {
    const auto d = cancel.deadline();
    if (cancel.cancel_requested() || (d && Clock::now() > *d + kKillGrace) ||
        (done && Clock::now() > answered + kKillGrace))
      child.kill();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  sup.drain_stderr();
  if (child.killed() && !(done && !cancel.cancel_requested())) {
    if (cancel.deadline_passed())
      throw Cancelled("the worker process was still running " +
                      std::to_string(std::chrono::seconds(kKillGrace).count()) +
                      " s after the deadline and was killed");
    throw Cancelled("the worker process was stopped");
  }
  if (failure) throw RpcError(failure->error_code(), failure->error_message());
  if (child.killed()) return out;  // complete, then killed for lingering at exit
  const int st = child.status();
  const std::string words = sup.last_words();
  const std::string said = words.empty() ? "" : "; its last output: " + words;
  if (WIFSIGNALED(st))
    throw RpcError(grpc::StatusCode::INTERNAL,
                   "worker process died of signal " + signal_text(WTERMSIG(st)) +
                       " while running the job" + said);
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0 || !have_header || !have_summary)
    throw RpcError(grpc::StatusCode::INTERNAL,
                   "worker process exited with status " +
                       std::to_string(WIFEXITED(st) ? WEXITSTATUS(st) : -1) +
                       " without a complete result" + said);
  return out;
}

}  // namespace remesh::server

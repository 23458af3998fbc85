#pragma once
/// @file server_process.h
/// Test helpers that run the real binaries as child processes: remesh-server on 127.0.0.1 with
/// port 0 (or a fixed port) and --port-file, its stderr (one JSON line per job) in a file, its
/// resident memory from /proc; any other program (remesh-client, test peers) with its stdout
/// and stderr in files and a bounded wait. Header-only; POSIX (fork/execv, waitpid) and Linux
/// (PR_SET_PDEATHSIG: a child dies with the test, even when ctest kills the test on a timeout).

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace remesh::test_support {

using namespace std::chrono_literals;

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif
/// True in a sanitizer build: the binaries of the same build (remesh-server) are sanitized
/// too, their RSS includes shadow memory and ASan's quarantine of freed blocks (256 MiB), and
/// they run several times slower; memory bounds are not asserted then.

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_file(const std::filesystem::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary);
  out << bytes;
  if (!out) throw std::runtime_error("cannot write " + p.string());
}

/// Polls `pred` every 5 ms until it holds or `timeout` passes; returns its last value.
template <class Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

/// A fresh directory under the system temp dir, removed on destruction.
class TempDir {
 public:
  explicit TempDir(const std::string& prefix) {
    static std::atomic<int> counter{0};
    path_ = std::filesystem::temp_directory_path() /
            (prefix + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

/// A child process: argv[0] is the program's path; stdout and stderr go to files (empty path =
/// /dev/null). Killed (SIGKILL) and reaped on destruction if still running, and killed by the
/// kernel when the thread that started it exits (start it from a thread that outlives it:
/// the tests start children from the test's main thread).
class Process {
 public:
  Process() = default;
  Process(std::vector<std::string> argv, const std::filesystem::path& out,
          const std::filesystem::path& err) {
    start(std::move(argv), out, err);
  }
  ~Process() { kill_and_reap(); }
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  void start(std::vector<std::string> argv, const std::filesystem::path& out,
             const std::filesystem::path& err) {
    kill_and_reap();
    const std::string o = out.empty() ? "/dev/null" : out.string();
    const std::string e = err.empty() ? "/dev/null" : err.string();
    std::vector<char*> args;
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    // Checked before the fork: the child may only make async-signal-safe calls.
    if (::access(args[0], X_OK) != 0)
      throw std::runtime_error("cannot execute " + argv[0] + ": " + std::strerror(errno));
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw std::runtime_error("fork for " + argv[0] + " failed: " + std::strerror(errno));
    if (pid == 0) {
      // The child: die with the parent (also when the parent is SIGKILLed), files, exec.
      if (::prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || ::getppid() != parent) ::_exit(127);
      const int in_fd = ::open("/dev/null", O_RDONLY);
      const int out_fd = ::open(o.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      const int err_fd = ::open(e.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      if (in_fd < 0 || out_fd < 0 || err_fd < 0) ::_exit(127);
      ::dup2(in_fd, 0), ::dup2(out_fd, 1), ::dup2(err_fd, 2);
      for (int fd : {in_fd, out_fd, err_fd})
        if (fd > 2) ::close(fd);
      ::execve(args[0], args.data(), environ);
      ::_exit(127);
    }
    pid_ = pid;
    status_.reset();
  }

  pid_t pid() const { return pid_; }
  /// True while the child has not exited (reaps it when it has).
  bool running() {
    if (pid_ <= 0 || status_) return false;
    int st = 0;
    const pid_t r = ::waitpid(pid_, &st, WNOHANG);
    if (r == pid_) {
      status_ = st;
      return false;
    }
    return r == 0;
  }
  void signal(int sig) {
    if (running()) ::kill(pid_, sig);
  }
  /// Waits up to `timeout` for the exit; the raw waitpid status, or nullopt on timeout.
  std::optional<int> wait(std::chrono::milliseconds timeout) {
    wait_until([&] { return !running(); }, timeout);
    return status_;
  }
  /// The exit code (0..255), -signal when killed, or nullopt while running / on timeout.
  std::optional<int> exit_code(std::chrono::milliseconds timeout) {
    const auto st = wait(timeout);
    if (!st) return std::nullopt;
    if (WIFEXITED(*st)) return WEXITSTATUS(*st);
    if (WIFSIGNALED(*st)) return -WTERMSIG(*st);
    return std::nullopt;
  }
  void kill_and_reap() {
    if (pid_ > 0 && !status_) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      if (::waitpid(pid_, &st, 0) == pid_) status_ = st;
    }
  }
  /// VmRSS of the child in KiB (0 when it is gone).
  long rss_kb() const {
    std::ifstream in("/proc/" + std::to_string(pid_) + "/status");
    std::string line;
    while (std::getline(in, line))
      if (line.rfind("VmRSS:", 0) == 0) return std::strtol(line.c_str() + 6, nullptr, 10);
    return 0;
  }

 private:
  pid_t pid_ = -1;
  std::optional<int> status_;
};

/// remesh-server as a child process on 127.0.0.1 (port 0 = a free one) with --port-file.
class ServerProcess {
 public:
  /// @param binary path of remesh-server; @param args extra flags; @param dir work directory
  /// (port file and log live there).
  ServerProcess(std::string binary, std::vector<std::string> args, std::filesystem::path dir)
      : binary_(std::move(binary)), args_(std::move(args)), dir_(std::move(dir)) {}
  ~ServerProcess() { kill(); }

  /// Starts the server on `port` (0 = any free port) and waits until its port file appears.
  /// @throws std::runtime_error (with the server's stderr) when it does not start in time.
  void start(int port = 0, std::chrono::milliseconds timeout = 15000ms) {
    const auto port_file = dir_ / "port";
    std::filesystem::remove(port_file);
    std::vector<std::string> argv{binary_, "--listen", "127.0.0.1:" + std::to_string(port),
                                  "--port-file", port_file.string()};
    argv.insert(argv.end(), args_.begin(), args_.end());
    ++starts_;
    log_path_ = dir_ / ("server-" + std::to_string(starts_) + ".log");
    proc_.start(argv, {}, log_path_);
    if (!wait_until([&] { return !slurp(port_file).empty() || !proc_.running(); }, timeout) ||
        slurp(port_file).empty())
      throw std::runtime_error("remesh-server did not start: " + slurp(log_path_));
    port_ = std::stoi(slurp(port_file));
  }
  /// Same port as the last start (a restart after a crash, for example).
  void restart() { start(port_); }

  int port() const { return port_; }
  std::string address() const { return "127.0.0.1:" + std::to_string(port_); }
  pid_t pid() const { return proc_.pid(); }
  bool running() { return proc_.running(); }
  long rss_kb() const { return proc_.rss_kb(); }
  Process& process() { return proc_; }
  void kill() { proc_.kill_and_reap(); }
  /// SIGTERM and wait for the exit code (graceful shutdown).
  std::optional<int> terminate(std::chrono::milliseconds timeout = 15000ms) {
    proc_.signal(SIGTERM);
    return proc_.exit_code(timeout);
  }

  /// The server's stderr of the current (last) run.
  std::string log() const { return slurp(log_path_); }
  /// Its per-job lines ({"event":"job",...}).
  std::vector<std::string> job_lines() const {
    std::vector<std::string> r;
    std::istringstream in(log());
    std::string line;
    while (std::getline(in, line))
      if (line.find("\"event\":\"job\"") != std::string::npos) r.push_back(line);
    return r;
  }
  /// Waits until at least `n` job lines were logged.
  bool wait_job_lines(size_t n, std::chrono::milliseconds timeout = 5000ms) const {
    return wait_until([&] { return job_lines().size() >= n; }, timeout);
  }

 private:
  std::string binary_;
  std::vector<std::string> args_;
  std::filesystem::path dir_;
  std::filesystem::path log_path_;
  Process proc_;
  int port_ = 0;
  int starts_ = 0;
};

/// The string value of "key":"..." in a one-line JSON object ("" when absent; no unescaping).
inline std::string json_field(const std::string& line, const std::string& key) {
  const std::string k = "\"" + key + "\":";
  const auto at = line.find(k);
  if (at == std::string::npos) return "";
  auto b = at + k.size();
  if (b < line.size() && line[b] == '"') {
    const auto e = line.find('"', b + 1);
    return line.substr(b + 1, e == std::string::npos ? std::string::npos : e - b - 1);
  }
  const auto e = line.find_first_of(",}", b);
  return line.substr(b, e == std::string::npos ? std::string::npos : e - b);
}

}  // namespace remesh::test_support

#include "client/batch.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include <google/protobuf/io/coded_stream.h>
#include <google/protobuf/io/zero_copy_stream_impl_lite.h>
#include <grpcpp/grpcpp.h>
#include <nlohmann/json.hpp>

#include "client/cli_support.h"
#include "core/io/mesh_io.h"
#include "core/pipeline/metrics.h"
#include "core/util/errors.h"
#include "core/util/json.h"
#include "server/proto_convert.h"

namespace remesh::client {

namespace fs = std::filesystem;

namespace {

constexpr const char* kManifest = "manifest.jsonl";

bool is_mesh_file(const fs::path& p) {
  std::string e = p.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".obj" || e == ".drc" || e == ".ply" || e == ".off" || e == ".stl" ||
         e == ".glb" || e == ".gltf";
}

/// The output's extension for an input path: `ext` when given, else the input's own
/// (.gltf -> .glb: glTF output is binary only).
std::string output_extension(const fs::path& in, const std::string& ext) {
  if (!ext.empty()) return ext[0] == '.' ? ext : "." + ext;
  std::string e = in.extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return std::tolower(c); });
  return e == ".gltf" ? ".glb" : e;
}

std::vector<std::string> split_targets(const std::string& target) {
  std::vector<std::string> r;
  size_t start = 0;
  while (start <= target.size()) {
    const size_t comma = std::min(target.find(',', start), target.size());
    std::string t = cli::trim(target.substr(start, comma - start));
    if (!t.empty()) r.push_back(std::move(t));
    start = comma + 1;
  }
  if (r.empty()) throw InvalidInput("--server: no target given");
  return r;
}

bool transient(const RemeshError& e, bool we_cancelled) {
  using C = grpc::StatusCode;
  switch (static_cast<C>(e.code)) {
    case C::UNAVAILABLE:
    case C::ABORTED:
    case C::UNKNOWN:
    case C::DATA_LOSS: return true;
    case C::CANCELLED: return !we_cancelled;
    case C::RESOURCE_EXHAUSTED: return e.retry_after_ms > 0;  // a full queue, not a limit
    default: return false;
  }
}

/// FNV-1a, 64 bits, as 16 hex digits.
std::string fnv1a_hex(const std::string& bytes) {
  uint64_t h = 1469598103934665603ull;
  for (const unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

/// The manifest: appended under a lock, one line per ended job, fsync'd.
class Manifest {
 public:
  explicit Manifest(const fs::path& path) : path_(path) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (fd_ < 0) throw InvalidInput(path.string() + ": cannot open the manifest for appending");
  }
  ~Manifest() {
    if (fd_ >= 0) ::close(fd_);
  }
  Manifest(const Manifest&) = delete;
  Manifest& operator=(const Manifest&) = delete;

  void append(const BatchRecord& r, const std::string& job) {
    std::ostringstream o;
    o << "{\"input\":" << json_quote(r.input) << ",\"output\":" << json_quote(r.output)
      << ",\"status\":" << json_quote(r.status) << ",\"code\":" << json_quote(r.code)
      << ",\"message\":" << json_quote(r.message) << ",\"attempts\":" << r.attempts
      << ",\"replica\":" << json_quote(r.replica) << ",\"seconds\":" << r.seconds
      << ",\"job\":" << json_quote(job) << ",\"summary\":" << r.summary_json << "}\n";
    const std::string line = o.str();
    std::lock_guard lock(mu_);
    size_t off = 0;
    while (off < line.size()) {
      const ssize_t n = ::write(fd_, line.data() + off, line.size() - off);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) throw std::runtime_error(path_.string() + ": cannot append to the manifest");
      off += static_cast<size_t>(n);
    }
    ::fsync(fd_);
  }

 private:
  fs::path path_;
  int fd_ = -1;
  std::mutex mu_;
};

struct Earlier {
  std::string status, code, message, replica, job, summary_json = "{}";
  int attempts = 0;
  double seconds = 0;
};

/// The latest record per input of an existing manifest (a torn last line is ignored).
std::map<std::string, Earlier> read_manifest(const fs::path& path) {
  std::map<std::string, Earlier> r;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (cli::trim(line).empty()) continue;
    const auto j = nlohmann::json::parse(line, nullptr, /*allow_exceptions=*/false);
    if (!j.is_object() || !j.contains("input") || !j["input"].is_string()) continue;
    Earlier e;
    e.status = j.value("status", "");
    e.code = j.value("code", "");
    e.message = j.value("message", "");
    e.replica = j.value("replica", "");
    e.job = j.value("job", "");
    e.attempts = j.value("attempts", 0);
    e.seconds = j.value("seconds", 0.0);
    if (j.contains("summary")) e.summary_json = j["summary"].dump();
    r[j["input"].get<std::string>()] = std::move(e);
  }
  return r;
}

std::string fmt_seconds(double s) {
  char buf[32];
  if (s < 60) std::snprintf(buf, sizeof buf, "%.0f s", s);
  else std::snprintf(buf, sizeof buf, "%.0f min %02.0f s", std::floor(s / 60), std::fmod(s, 60));
  return buf;
}

}  // namespace

bool BatchReport::all_ok() const {
  return std::all_of(records.begin(), records.end(), [](const BatchRecord& r) {
    return r.status == "ok" || r.status == "skipped-ok";
  });
}

std::vector<BatchItem> batch_items(const std::string& in, const std::string& out_dir,
                                   const std::string& output_ext) {
  std::error_code ec;
  const fs::path root(in);
  std::vector<BatchItem> items;
  if (fs::is_directory(root, ec)) {
    const fs::path out_abs = fs::weakly_canonical(fs::absolute(out_dir), ec);
    std::vector<fs::path> files;
    for (auto it = fs::recursive_directory_iterator(root, fs::directory_options::skip_permission_denied, ec);
         it != fs::recursive_directory_iterator(); it.increment(ec)) {
      if (ec) break;
      if (it->is_directory() && fs::weakly_canonical(fs::absolute(it->path()), ec) == out_abs) {
        it.disable_recursion_pending();  // the outputs of an earlier run are not inputs
        continue;
      }
      if (it->is_regular_file() && is_mesh_file(it->path())) files.push_back(it->path());
    }
    if (ec) throw InvalidInput(in + ": cannot list the directory: " + ec.message());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      fs::path rel = fs::relative(f, root);
      rel.replace_extension(output_extension(f, output_ext));
      items.push_back({fs::absolute(f).lexically_normal().string(), (fs::path(out_dir) / rel).string()});
    }
  } else if (fs::is_regular_file(root, ec)) {
    std::ifstream list(root);
    std::string line;
    int line_no = 0;
    while (std::getline(list, line)) {
      ++line_no;
      const std::string p = cli::trim(line);
      if (p.empty() || p[0] == '#') continue;
      fs::path f(p);
      if (f.is_relative()) f = root.parent_path() / f;
      if (!is_mesh_file(f))
        throw InvalidInput(in + " line " + std::to_string(line_no) + ": '" + p +
                           "' is not a mesh file (.obj .drc .ply .off .stl .glb .gltf)");
      fs::path out = fs::path(out_dir) / f.filename();
      out.replace_extension(output_extension(f, output_ext));
      items.push_back({fs::absolute(f).lexically_normal().string(), out.string()});
    }
  } else {
    throw InvalidInput(in + ": no such directory or list file");
  }
  if (items.empty()) throw InvalidInput(in + ": no mesh files (.obj .drc .ply .off .stl .glb .gltf)");
  std::map<std::string, std::string> seen;
  for (const auto& it : items) {
    if (fs::weakly_canonical(fs::absolute(it.output), ec) == fs::path(it.input))
      throw InvalidInput("batch: " + it.input + " would be overwritten by its own output (give "
                         "another OUT_DIR or --format)");
    auto [pos, fresh] = seen.emplace(it.output, it.input);
    if (!fresh)
      throw InvalidInput("batch: " + pos->second + " and " + it.input + " would both be written to " +
                         it.output);
  }
  return items;
}

std::string job_fingerprint(const Job& job) {
  v1::JobSpec spec;
  *spec.mutable_options() = convert::to_proto(job.options);
  spec.set_draco_quantization_bits(job.draco_bits);
  spec.set_glb_uncompressed(job.glb_uncompressed);
  spec.set_time_limit_s(job.time_limit_s);
  spec.set_report(job.report);
  std::string bytes;
  {
    google::protobuf::io::StringOutputStream sos(&bytes);
    google::protobuf::io::CodedOutputStream cos(&sos);
    cos.SetSerializationDeterministic(true);
    spec.SerializeToCodedStream(&cos);
  }
  return fnv1a_hex(bytes);
}

BatchReport run_batch(const std::vector<BatchItem>& items, const std::string& out_dir,
                      const BatchOptions& options) {
  if (options.jobs < 1 || options.jobs > 1024)
    throw InvalidInput("--jobs: " + std::to_string(options.jobs) + " is out of range (1..1024)");
  if (options.attempts < 1 || options.attempts > 100)
    throw InvalidInput("--attempts: " + std::to_string(options.attempts) +
                       " is out of range (1..100)");
  pipeline::validate_options(options.job.options);
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) throw InvalidInput(out_dir + ": cannot create the directory");

  const std::string job_fp = job_fingerprint(options.job);
  const auto earlier = read_manifest(fs::path(out_dir) / kManifest);
  Manifest manifest(fs::path(out_dir) / kManifest);

  // Replicas: a comma list is one channel each; one target is one round_robin channel.
  const auto targets = split_targets(options.target);
  std::vector<std::unique_ptr<RemeshClient>> replicas;
  for (const auto& t : targets) {
    ClientOptions c = options.client;
    c.server = t;
    c.retries = 0;  // the batch retries, on another replica
    c.round_robin = true;
    replicas.push_back(std::make_unique<RemeshClient>(c));
  }
  std::mutex down_mu;
  std::vector<std::chrono::steady_clock::time_point> down_until(replicas.size());
  auto pick = [&](size_t preferred) {
    std::lock_guard lock(down_mu);
    const auto now = std::chrono::steady_clock::now();
    for (size_t k = 0; k < replicas.size(); ++k) {
      const size_t r = (preferred + k) % replicas.size();
      if (down_until[r] <= now) return r;
    }
    return preferred % replicas.size();  // all recently failed: try the preferred one
  };

  BatchReport report;
  report.records.resize(items.size());
  std::vector<size_t> todo;
  for (size_t i = 0; i < items.size(); ++i) {
    auto& rec = report.records[i];
    rec.input = items[i].input;
    rec.output = items[i].output;
    const auto e = earlier.find(items[i].input);
    const bool same_job = e != earlier.end() && e->second.job == job_fp;
    if (same_job && ((e->second.status == "ok" && fs::exists(items[i].output)) ||
                     e->second.status == "refused")) {
      rec.status = "skipped-" + e->second.status;
      rec.code = e->second.code;
      rec.message = e->second.message;
      rec.attempts = e->second.attempts;
      rec.replica = e->second.replica;
      rec.seconds = e->second.seconds;
      rec.summary_json = e->second.summary_json;
      ++report.skipped;
      continue;
    }
    todo.push_back(i);
  }

  std::atomic<size_t> next{0};
  std::atomic<int> done{0}, failed{0}, in_flight{0};
  std::mutex count_mu;
  const size_t total = todo.size();

  auto run_one = [&](size_t i) {
    BatchRecord& rec = report.records[i];
    const auto start = std::chrono::steady_clock::now();
    Job job = options.job;
    try {
      job.mesh = cli::read_file(items[i].input);
      job.input_format = std::string(io::format_name(io::format_from_path(items[i].input)));
      job.output_format = cli::output_target(items[i].output, job.options).name;
    } catch (const std::exception& e) {  // unreadable here: "failed", a rerun tries again
      rec.status = "failed";
      rec.code = "INVALID_ARGUMENT";
      rec.message = e.what();
    }
    job.tag = items[i].input;
    int backoff_ms = 100;
    std::mt19937 rng(static_cast<unsigned>(i) * 2654435761u + 1);
    size_t replica = i % replicas.size();
    int queue_waits = 0;  // a full queue is a wait, not a failed attempt (up to 100 of them)
    for (int attempt = 1; rec.status.empty() && attempt <= options.attempts; ++attempt) {
      replica = pick(replica);
      rec.attempts = attempt;
      rec.replica = targets[replica];
      JobOutcome out;
      try {
        out = replicas[replica]->submit(job);
      } catch (const RemeshError& e) {
        rec.code = e.code_name;
        rec.message = e.message;
        if (!transient(e, false)) {
          rec.status = "refused";
          break;
        }
        const bool queue_full = e.code == static_cast<int>(grpc::StatusCode::RESOURCE_EXHAUSTED);
        if (queue_full && ++queue_waits <= 100) --attempt;
        if (!queue_full) {
          std::lock_guard lock(down_mu);
          down_until[replica] = std::chrono::steady_clock::now() + std::chrono::seconds(2);
        }
        replica = (replica + 1) % replicas.size();
        if (attempt < options.attempts) {
          const int jitter = std::uniform_int_distribution<int>(0, backoff_ms / 2)(rng);
          std::this_thread::sleep_for(
              std::chrono::milliseconds(std::max(e.retry_after_ms, backoff_ms + jitter)));
          backoff_ms = std::min(backoff_ms * 2, 2000);
        }
        continue;
      } catch (const InvalidInput& e) {  // the job itself (options)
        rec.status = "refused";
        rec.code = "INVALID_ARGUMENT";
        rec.message = e.what();
        break;
      }
      if (!out.peer.empty())  // "ipv4:10.0.0.7:50051" -> "10.0.0.7:50051"
        rec.replica = out.peer.substr(out.peer.rfind("ipv", 0) == 0 ? out.peer.find(':') + 1 : 0);
      try {  // atomically: a temporary file beside the output, renamed over it
        fs::create_directories(fs::path(items[i].output).parent_path());
        const std::string tmp = items[i].output + ".tmp." + std::to_string(::getpid()) + "." +
                                std::to_string(i);
        cli::write_file(tmp, out.result);
        fs::rename(tmp, items[i].output);
        rec.status = "ok";
        rec.code = "OK";
        rec.message.clear();
        rec.summary_json = pipeline::to_json(out.summary, "ok", out.timings);
      } catch (const std::exception& e) {
        rec.status = "failed";
        rec.code = "INTERNAL";
        rec.message = std::string("writing the output: ") + e.what();
      }
    }
    if (rec.status.empty()) {
      rec.status = "failed";
      rec.message = "gave up after " + std::to_string(rec.attempts) + " attempts: " + rec.message;
    }
    rec.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    manifest.append(rec, job_fp);
    std::lock_guard lock(count_mu);
    if (rec.status == "ok") ++report.ok;
    else if (rec.status == "refused") ++report.refused;
    else ++report.failed;
    if (rec.status != "ok") ++failed;
    ++done;
  };

  const bool live = options.progress && isatty(STDERR_FILENO);
  std::mutex wake_mu;
  std::condition_variable wake;
  std::atomic<bool> finished{false};
  std::thread progress;
  if (live && total > 0) {
    progress = std::thread([&] {
      std::unique_lock lock(wake_mu);
      while (!finished) {
        wake.wait_for(lock, std::chrono::milliseconds(500));
        const double el =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        const int d = done;
        const double rate = el > 0 ? d / el : 0;
        std::cerr << "\r\033[Kbatch: " << d << "/" << total << " done, " << failed
                  << " failed, " << in_flight << " in flight";
        if (d > 0) {
          char buf[64];
          std::snprintf(buf, sizeof buf, ", %.2f jobs/s, ETA ", rate);
          std::cerr << buf << fmt_seconds((total - d) / rate);
        }
        std::cerr << std::flush;
      }
      std::cerr << "\r\033[K" << std::flush;
    });
  }
  std::vector<std::thread> pool;
  const int n = static_cast<int>(std::min<size_t>(options.jobs, total));
  for (int t = 0; t < n; ++t) {
    pool.emplace_back([&] {
      for (size_t k; (k = next++) < total;) {
        ++in_flight;
        run_one(todo[k]);
        --in_flight;
      }
    });
  }
  for (auto& t : pool) t.join();
  finished = true;
  wake.notify_all();
  if (progress.joinable()) progress.join();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace remesh::client

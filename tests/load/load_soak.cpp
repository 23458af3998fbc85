// load_soak: many concurrent clients, a mix of jobs, one real remesh-server (a child process).
//
//   load_soak --server-bin PATH [--clients 32] [--jobs 300] [--rounds 3] [--workers 2]
//             [--max-queue 8] [--seed 1] [--report FILE]
//
// Starts PATH on 127.0.0.1:0 (--workers, --max-queue, --max-vertices 5000), then `clients`
// threads, each with its own RemeshClient (channel), pull jobs from a shared counter, in
// `rounds` rounds of jobs/rounds each. Every job has its own scaled and translated sphere, so a
// result that came back to the wrong client (or from another job) fails its bounding-box check.
// Kinds (by job number): valid OBJ (optimize 1-2), valid Draco (lossless, passthrough), bad OBJ
// bytes, bad spec (degree 9), cancelled after the first metrics event, over the vertex limit.
// Queue-full refusals are retried by the client library (backoff, retry-after-ms).
// Checks: every job ends with its kind's status (valid: OK, or RESOURCE_EXHAUSTED "queue full"
// after all retries, counted apart), every result passes its check, the server never exits,
// every stream has a log line, no INTERNAL/UNKNOWN status, the server's RSS at the end of the
// last round is within max(16 MiB, 10%) of the end of the first round, and SIGTERM exits 0.
// Prints jobs/s, latency p50/p99 (all jobs and OK jobs), peak RSS. Exit 0 = every check passed.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "client/remesh_client.h"
#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "tests/support/server_process.h"

namespace {

using namespace remesh;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

enum class Kind { valid_obj, valid_draco, bad_bytes, bad_spec, cancelled, over_limit };
const char* kind_name(Kind k) {
  switch (k) {
    case Kind::valid_obj: return "valid_obj";
    case Kind::valid_draco: return "valid_draco";
    case Kind::bad_bytes: return "bad_bytes";
    case Kind::bad_spec: return "bad_spec";
    case Kind::cancelled: return "cancelled";
    case Kind::over_limit: return "over_limit";
  }
  return "?";
}

/// Mix per 10 jobs: 4 OBJ, 2 Draco, 1 bad bytes, 1 bad spec, 1 cancelled, 1 over limit.
Kind kind_of(int job) {
  static const Kind mix[10] = {Kind::valid_obj, Kind::valid_draco, Kind::bad_bytes, Kind::valid_obj,
                               Kind::cancelled, Kind::valid_obj, Kind::bad_spec, Kind::valid_draco,
                               Kind::over_limit, Kind::valid_obj};
  return mix[job % 10];
}

struct Args {
  std::string server_bin;
  int clients = 32, jobs = 300, rounds = 3, workers = 2, max_queue = 8;
  unsigned seed = 1;
  std::string report;
};

struct Box {
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  void add(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
};
Box box_of(const TriMesh& m) {
  Box b;
  for (auto v : m.vertices()) b.add(m.point(v));
  return b;
}

/// Job `i`'s sphere: radius 1 + (i % 17) / 8, centre (10 i, -7 i, 3 i).
TriMesh job_mesh(int i, int level) {
  TriMesh m = shapes::icosphere(level, 1.0 + (i % 17) / 8.0);
  const Vec3 t(10.0 * i, -7.0 * i, 3.0 * i);
  for (auto v : m.vertices()) m.point(v) += t;
  return m;
}

struct Outcome {
  Kind kind;
  std::string status;  // "OK" or the code name
  std::string problem;  // a failed check; "" = fine
  double seconds = 0;
  int attempts = 0;
  bool queue_full = false;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(std::ceil(p * v.size())) - (p > 0 ? 1 : 0));
  return v[i];
}

Outcome run_job(client::RemeshClient& c, int i) {
  Outcome o;
  o.kind = kind_of(i);
  client::Job j;
  j.tag = "soak-" + std::to_string(i);
  TriMesh input;
  switch (o.kind) {
    case Kind::valid_obj:
      input = job_mesh(i, 2);
      j.mesh = io::encode_mesh(input, io::MeshFormat::obj);
      j.options.optimize_iterations = 1 + i % 2;
      break;
    case Kind::valid_draco:
      input = job_mesh(i, 3);
      j.mesh = io::encode_mesh(input, io::MeshFormat::draco);
      j.input_format = "draco";
      break;
    case Kind::bad_bytes:
      j.mesh = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 q" + std::to_string(i) + "\n";
      break;
    case Kind::bad_spec:
      j.mesh = io::encode_mesh(job_mesh(i, 1), io::MeshFormat::obj);
      j.options.degree = 9;
      break;
    case Kind::cancelled:
      // 100 mean-curvature-flow steps (~1 s); cancelled after the first one.
      j.mesh = io::encode_mesh(job_mesh(i, 3), io::MeshFormat::obj);
      j.options.evolve_dt = 0.0005;
      j.options.evolve_time = 0.05;
      break;
    case Kind::over_limit:
      j.mesh = io::encode_mesh(job_mesh(i, 5), io::MeshFormat::obj);  // 10242 > 5000 vertices
      break;
  }
  CancelToken cancel;
  const auto t0 = Clock::now();
  try {
    const auto r = c.submit(
        j,
        [&](const pipeline::IterationMetrics& m) {
          if (o.kind == Kind::cancelled && m.stage != "input") cancel.cancel();
        },
        &cancel);
    o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    o.status = "OK";
    o.attempts = r.attempts;
    if (o.kind == Kind::valid_obj || o.kind == Kind::valid_draco) {
      const TriMesh out = io::decode_mesh(r.result, o.kind == Kind::valid_draco ? io::MeshFormat::draco
                                                                                : io::MeshFormat::obj);
      const Box in_box = box_of(input), out_box = box_of(out);
      const double size = (in_box.hi - in_box.lo).norm();
      const double centre_err = ((out_box.hi + out_box.lo) / 2 - (in_box.hi + in_box.lo) / 2).norm();
      const double extent_err = ((out_box.hi - out_box.lo) - (in_box.hi - in_box.lo)).norm();
      if (out.n_vertices() != input.n_vertices())
        o.problem = "vertex count " + std::to_string(out.n_vertices()) + " != " +
                    std::to_string(input.n_vertices());
      else if (centre_err > 0.02 * size || extent_err > 0.05 * size)
        o.problem = "bounding box of another mesh (centre off by " + std::to_string(centre_err) +
                    ", extent by " + std::to_string(extent_err) + ")";
      if (r.history.empty() || r.history.front().vertices != static_cast<int64_t>(input.n_vertices()))
        o.problem += " metrics of another job";
    } else {
      o.problem = "succeeded but should have failed";
    }
  } catch (const client::RemeshError& e) {
    o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    o.status = e.code_name;
    const bool full = e.code_name == "RESOURCE_EXHAUSTED" && e.message.find("queue full") != std::string::npos;
    o.queue_full = full;
    std::string want;
    switch (o.kind) {
      case Kind::valid_obj:
      case Kind::valid_draco: want = full ? e.code_name : "OK"; break;
      case Kind::bad_bytes:
        want = "INVALID_ARGUMENT";
        if (e.message.find("line 4") == std::string::npos && !full) o.problem = "message: " + e.message;
        break;
      case Kind::bad_spec:
        want = "INVALID_ARGUMENT";
        if (e.message.find("degree") == std::string::npos && !full) o.problem = "message: " + e.message;
        break;
      case Kind::cancelled: want = "CANCELLED"; break;
      case Kind::over_limit:
        want = "RESOURCE_EXHAUSTED";
        if (e.message.find("max_vertices") == std::string::npos && !full) o.problem = "message: " + e.message;
        break;
    }
    if (full) want = e.code_name;  // the queue was full after every retry: definite, counted
    if (o.status != want) o.problem = "status " + o.status + " (want " + want + "): " + e.message;
  } catch (const std::exception& e) {
    o.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    o.status = "EXCEPTION";
    o.problem = e.what();
  }
  return o;
}

bool parse(int argc, char** argv, Args& a) {
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (i + 1 >= argc) return false;
    const std::string v = argv[++i];
    if (k == "--server-bin") a.server_bin = v;
    else if (k == "--clients") a.clients = std::stoi(v);
    else if (k == "--jobs") a.jobs = std::stoi(v);
    else if (k == "--rounds") a.rounds = std::stoi(v);
    else if (k == "--workers") a.workers = std::stoi(v);
    else if (k == "--max-queue") a.max_queue = std::stoi(v);
    else if (k == "--seed") a.seed = static_cast<unsigned>(std::stoul(v));
    else if (k == "--report") a.report = v;
    else return false;
  }
  return !a.server_bin.empty() && a.clients > 0 && a.jobs > 0 && a.rounds > 0;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  if (!parse(argc, argv, a)) {
    std::cerr << "usage: load_soak --server-bin PATH [--clients N] [--jobs N] [--rounds N] "
                 "[--workers N] [--max-queue N] [--seed N] [--report FILE]\n";
    return 2;
  }
  test_support::TempDir dir("remesh-soak");
  test_support::ServerProcess server(
      a.server_bin,
      {"--workers", std::to_string(a.workers), "--max-queue", std::to_string(a.max_queue),
       "--max-vertices", "5000", "--job-time-limit", "60", "--drain-timeout", "10"},
      dir.path());
  try {
    server.start();
  } catch (const std::exception& e) {
    std::cerr << "load_soak: " << e.what() << "\n";
    return 1;
  }

  // RSS sampler.
  std::atomic<bool> stop{false};
  std::mutex rss_mu;
  std::vector<long> rss_samples;
  std::thread sampler([&] {
    while (!stop) {
      const long kb = server.rss_kb();
      {
        std::lock_guard lock(rss_mu);
        rss_samples.push_back(kb);
      }
      std::this_thread::sleep_for(50ms);
    }
  });

  std::vector<Outcome> outcomes(a.jobs);
  std::vector<long> round_end_rss;
  const int per_round = (a.jobs + a.rounds - 1) / a.rounds;
  const auto t0 = Clock::now();
  bool server_died = false;
  for (int round = 0; round < a.rounds; ++round) {
    const int begin = round * per_round, end = std::min(a.jobs, begin + per_round);
    std::atomic<int> next{begin};
    std::vector<std::thread> clients;
    for (int k = 0; k < a.clients; ++k)
      clients.emplace_back([&] {
        client::ClientOptions co;
        co.server = server.address();
        co.timeout_s = 60;
        co.retries = 30;
        co.backoff_ms = 20;
        co.max_backoff_ms = 400;
        client::RemeshClient c(co);
        for (int i; (i = next.fetch_add(1)) < end;) outcomes[i] = run_job(c, i);
      });
    for (auto& t : clients) t.join();
    if (!server.running()) {
      server_died = true;
      break;
    }
    test_support::wait_until([&] {
      const auto i = client::RemeshClient([&] {
        client::ClientOptions co;
        co.server = server.address();
        co.timeout_s = 5;
        return co;
      }()).info();
      return i.running_jobs == 0 && i.queue_depth == 0;
    }, 10s);
    std::this_thread::sleep_for(200ms);
    round_end_rss.push_back(server.rss_kb());
  }
  const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
  stop = true;
  sampler.join();

  // Checks.
  std::vector<std::string> failures;
  if (server_died) failures.push_back("the server exited during the soak:\n" + server.log());
  std::map<std::string, int> by_status;
  std::map<std::string, std::map<std::string, int>> by_kind;
  std::vector<double> lat_all, lat_ok;
  int problems = 0, queue_full = 0, retried = 0;
  for (int i = 0; i < a.jobs; ++i) {
    const auto& o = outcomes[i];
    if (o.status.empty()) {
      failures.push_back("job " + std::to_string(i) + " has no status");
      continue;
    }
    ++by_status[o.status];
    ++by_kind[kind_name(o.kind)][o.status];
    lat_all.push_back(o.seconds);
    if (o.status == "OK") lat_ok.push_back(o.seconds);
    if (o.queue_full) ++queue_full;
    if (o.attempts > 1) ++retried;
    if (!o.problem.empty()) {
      ++problems;
      if (problems <= 10)
        failures.push_back("job " + std::to_string(i) + " (" + kind_name(o.kind) + "): " + o.problem);
    }
  }
  if (problems > 10) failures.push_back(std::to_string(problems - 10) + " more job problems");
  const auto lines = server.job_lines();
  int internal = 0;
  for (const auto& l : lines) {
    const auto s = test_support::json_field(l, "status");
    if (s == "INTERNAL" || s == "UNKNOWN") ++internal;
  }
  if (internal) failures.push_back(std::to_string(internal) + " INTERNAL/UNKNOWN job lines");
  if (static_cast<int>(lines.size()) < a.jobs)
    failures.push_back("only " + std::to_string(lines.size()) + " job lines for " + std::to_string(a.jobs) + " jobs");
  long peak = 0;
  for (long kb : rss_samples) peak = std::max(peak, kb);
  if (round_end_rss.size() >= 2 && !test_support::kSanitized) {
    const long first = round_end_rss.front(), last = round_end_rss.back();
    const long allowed = std::max<long>(16 * 1024, first / 10);
    if (last - first > allowed)
      failures.push_back("server RSS grew from " + std::to_string(first) + " KiB (round 1) to " +
                         std::to_string(last) + " KiB (round " + std::to_string(round_end_rss.size()) + ")");
  }
  const auto rc = server.terminate(20s);
  if (!server_died && rc != 0)
    failures.push_back("SIGTERM: exit " + (rc ? std::to_string(*rc) : std::string("timeout")));

  std::ostringstream r;
  r.setf(std::ios::fixed);
  r.precision(3);
  r << "load_soak: " << a.jobs << " jobs, " << a.clients << " clients, " << a.workers << " workers, max-queue "
    << a.max_queue << ", " << a.rounds << " rounds, " << wall << " s\n";
  r << "  throughput      " << a.jobs / wall << " jobs/s\n";
  r << "  latency (all)   p50 " << percentile(lat_all, 0.5) << " s, p99 " << percentile(lat_all, 0.99)
    << " s, max " << percentile(lat_all, 1.0) << " s\n";
  r << "  latency (OK)    p50 " << percentile(lat_ok, 0.5) << " s, p99 " << percentile(lat_ok, 0.99) << " s ("
    << lat_ok.size() << " jobs)\n";
  r << "  statuses       ";
  for (const auto& [s, n] : by_status) r << " " << s << "=" << n;
  r << "\n  by kind:\n";
  for (const auto& [k, m] : by_kind) {
    r << "    " << k << ":";
    for (const auto& [s, n] : m) r << " " << s << "=" << n;
    r << "\n";
  }
  r << "  queue-full after all retries " << queue_full << ", jobs that needed retries " << retried
    << ", server job lines " << lines.size() << "\n";
  r << "  server RSS      peak " << peak / 1024.0 << " MiB (" << rss_samples.size() << " samples); end of rounds:";
  for (long kb : round_end_rss) r << " " << kb / 1024.0;
  r << " MiB" << (test_support::kSanitized ? " (sanitizer build: growth not checked)" : "") << "\n";
  r << "  server exit on SIGTERM " << (rc ? std::to_string(*rc) : std::string("none")) << "\n";
  r << "  result: " << (failures.empty() ? "PASS" : "FAIL") << "\n";
  for (const auto& f : failures) r << "  FAIL: " << f << "\n";
  std::cout << r.str();
  if (!a.report.empty()) std::ofstream(a.report, std::ios::app) << r.str();
  return failures.empty() ? 0 : 1;
}

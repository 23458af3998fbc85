// Service tests: a real server in-process on 127.0.0.1:0 (STYLE.md §4.11), driven by the
// real client library. Slow jobs use an injected runner (ServiceOptions::runner) that emits
// one metrics event per 10 ms until cancelled, so cancellation and limits are tested without
// depending on the speed of the real stages.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <sstream>
#include <mutex>
#include <thread>

#include <unistd.h>

#include <gtest/gtest.h>

#include "client/remesh_client.h"
#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "core/util/errors.h"
#include "server/server.h"

namespace remesh {
namespace {

using namespace std::chrono_literals;
using client::RemeshError;
using Clock = std::chrono::steady_clock;

std::string sphere_obj(int level) {
  return io::encode_mesh(shapes::icosphere(level), io::MeshFormat::obj);
}

/// A runner that iterates every 10 ms until cancelled, or for optimize_iterations iterations
/// when that is > 0.
server::JobRunner slow_runner(std::atomic<int>* started = nullptr) {
  return [started](TriMesh mesh, const pipeline::JobOptions& o,
                   const pipeline::ProgressCallback& progress, const CancelToken* cancel) {
    if (started) ++*started;
    pipeline::JobResult r;
    for (int i = 0;; ++i) {
      if (cancel && cancel->is_cancelled()) throw Cancelled("slow runner cancelled");
      pipeline::IterationMetrics m;
      m.stage = "optimize";
      m.iteration = i;
      m.vertices = static_cast<int64_t>(mesh.n_vertices());
      m.faces = static_cast<int64_t>(mesh.n_faces());
      if (progress) progress(m);
      std::this_thread::sleep_for(10ms);
      if (o.optimize_iterations > 0 && i + 1 >= o.optimize_iterations) break;
    }
    r.summary.stage = "summary";
    r.summary.vertices = static_cast<int64_t>(mesh.n_vertices());
    r.timings.push_back({.stage = "optimize", .seconds = 0.01, .iterations = 1});
    r.mesh = std::move(mesh);
    return r;
  };
}

template <class Pred>
bool wait_for(Pred pred, std::chrono::milliseconds timeout = 5000ms) {
  const auto end = Clock::now() + timeout;
  while (Clock::now() < end) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

class ServiceTest : public ::testing::Test {
 protected:
  void start(server::ServiceOptions options = {}, int health_port = -1,
             std::string tls_cert = {}, std::string tls_key = {}) {
    server::ServerConfig cfg;
    cfg.listen = "127.0.0.1:0";
    cfg.health_port = health_port;
    cfg.tls_cert_pem = std::move(tls_cert);
    cfg.tls_key_pem = std::move(tls_key);
    options.log = [this](const std::string& line) {
      std::lock_guard lock(log_mu_);
      log_.push_back(line);
    };
    cfg.service = std::move(options);
    server_ = std::make_unique<server::Server>(std::move(cfg));
  }
  void TearDown() override {
    if (server_) server_->shutdown(200ms, 500ms);
  }
  client::ClientOptions client_options() const {
    client::ClientOptions o;
    o.server = "127.0.0.1:" + std::to_string(server_->port());
    o.timeout_s = 30;  // every call has a deadline
    o.retries = 0;
    return o;
  }
  client::Job job(std::string mesh) const {
    client::Job j;
    j.mesh = std::move(mesh);
    j.input_format = "obj";
    return j;
  }
  RemeshError submit_error(const client::Job& j, client::ClientOptions o = {}) {
    if (o.server == client::ClientOptions{}.server) o = client_options();
    client::RemeshClient c(o);
    try {
      c.submit(j);
    } catch (const RemeshError& e) {
      return e;
    }
    ADD_FAILURE() << "the job succeeded";
    return RemeshError(0, "OK", "");
  }
  std::vector<std::string> logs() {
    std::lock_guard lock(log_mu_);
    return log_;
  }

  std::unique_ptr<server::Server> server_;
  std::mutex log_mu_;
  std::vector<std::string> log_;
};

TEST_F(ServiceTest, SuccessfulJobStreamsMetricsAndResult) {
  start();
  client::RemeshClient c(client_options());
  const std::string mesh = sphere_obj(2);
  int progress_calls = 0;
  const auto r = c.submit(job(mesh), [&](const pipeline::IterationMetrics&) { ++progress_calls; });
  EXPECT_FALSE(r.job_id.empty());
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(progress_calls, static_cast<int>(r.history.size()));
  EXPECT_EQ(r.history.front().stage, "input");
  EXPECT_EQ(r.history.front().vertices, 162);
  EXPECT_GT(r.history.front().min_angle_deg, 0);
  EXPECT_EQ(r.result_format, "obj");
  const TriMesh out = io::decode_mesh(r.result, io::MeshFormat::obj);
  EXPECT_EQ(static_cast<int64_t>(out.n_vertices()), r.summary.vertices);
  EXPECT_EQ(r.attempts, 1);
  ASSERT_TRUE(wait_for([&] { return !logs().empty(); }));
  const auto line = logs().back();
  EXPECT_NE(line.find("\"status\":\"OK\""), std::string::npos) << line;
  EXPECT_NE(line.find(r.job_id), std::string::npos) << line;
}

TEST_F(ServiceTest, DracoOutputRequested) {
  start();
  client::RemeshClient c(client_options());
  auto j = job(sphere_obj(2));
  j.output_format = "draco";
  j.draco_bits = 0;
  const auto r = c.submit(j);
  EXPECT_EQ(r.result_format, "draco");
  EXPECT_EQ(io::decode_mesh(r.result, io::MeshFormat::draco).n_faces(), 320u);
}

TEST_F(ServiceTest, BigMeshInManyChunks) {
  start();
  // 40962 vertices, with a vertex normal per vertex as many real OBJ files carry (`vn` is
  // read past): about 6 MB.
  const TriMesh sphere = shapes::icosphere(6);
  std::string mesh = io::encode_mesh(sphere, io::MeshFormat::obj);
  for (const auto v : sphere.vertices()) {
    const Vec3 n = sphere.point(v).normalized();
    mesh += "vn " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " +
            std::to_string(n.z()) + "\n";
  }
  ASSERT_GT(mesh.size(), 4u << 20) << "the test mesh must exceed gRPC's 4 MiB message limit";
  auto o = client_options();
  o.chunk_bytes = 256 << 10;
  client::RemeshClient c(o);
  const auto r = c.submit(job(mesh));
  EXPECT_EQ(r.history.front().vertices, 40962);
  EXPECT_GT(r.result.size(), 3u << 20);
  EXPECT_EQ(io::decode_mesh(r.result, io::MeshFormat::obj).n_vertices(), 40962u);
}

TEST_F(ServiceTest, MeshOver100MBEndToEnd) {
  // ARCHITECTURE.md §6: meshes of hundreds of MB must pass. An icosphere of 163,842 vertices
  // written as an exporter would (a `vn` per vertex, faces `f v//vn`) behind a large comment
  // block (provenance metadata): more than 100 MB up, about 17 MB of OBJ back.
  // The cost of a job grows with the vertex count, not the bytes, so this stays a few seconds.
  server::ServiceOptions so;
  so.max_mesh_bytes = 512ull << 20;
  start(so);
  const TriMesh sphere = shapes::icosphere(7);
  const size_t nv = sphere.n_vertices();
  constexpr size_t kHeaderBytes = 80'000'000;
  std::string mesh;
  {
    const std::string plain = io::encode_mesh(sphere, io::MeshFormat::obj);
    mesh.reserve(kHeaderBytes + plain.size() * 2);
    char buf[160];
    for (long i = 0; mesh.size() < kHeaderBytes; ++i) {
      // Lines of varying length, so no structure lines up with the chunk size.
      const int n = std::snprintf(buf, sizeof buf, "# scan %ld: station %ld, exposure %ld, %.*s\n",
                                  i, i % 97, i * 7 % 1013, static_cast<int>(i % 61),
                                  "calibrated pose, rolling-shutter corrected, merged pass");
      mesh.append(buf, static_cast<size_t>(n));
    }
    bool normals_written = false;
    size_t pos = 0;
    while (pos < plain.size()) {
      size_t end = plain.find('\n', pos);
      if (end == std::string::npos) end = plain.size();
      const std::string_view line(plain.data() + pos, end - pos);
      pos = end + 1;
      if (line.starts_with("v ")) {
        mesh += line;
        mesh += '\n';
        continue;
      }
      if (!line.starts_with("f ")) continue;
      if (!normals_written) {  // the normals before the faces that use them
        for (const auto v : sphere.vertices()) {
          const Vec3 nrm = sphere.point(v).normalized();
          const int n = std::snprintf(buf, sizeof buf, "vn %.9f %.9f %.9f\n", nrm.x(), nrm.y(),
                                      nrm.z());
          mesh.append(buf, static_cast<size_t>(n));
        }
        normals_written = true;
      }
      int a = 0, b = 0, c = 0;
      ASSERT_EQ(std::sscanf(std::string(line).c_str(), "f %d %d %d", &a, &b, &c), 3) << line;
      const int n = std::snprintf(buf, sizeof buf, "f %d//%d %d//%d %d//%d\n", a, a, b, b, c, c);
      mesh.append(buf, static_cast<size_t>(n));
    }
  }
  ASSERT_GT(mesh.size(), 100'000'000u) << "the test mesh must be larger than 100 MB";
  auto o = client_options();
  o.timeout_s = 300;
  client::RemeshClient c(o);
  const auto r = c.submit(job(std::move(mesh)));
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(r.history.front().vertices, static_cast<int64_t>(nv));
  EXPECT_EQ(r.summary.vertices, static_cast<int64_t>(nv));
  EXPECT_GT(r.result.size(), 4u << 20);
  const TriMesh out = io::decode_mesh(r.result, io::MeshFormat::obj);
  EXPECT_EQ(out.n_vertices(), nv);
  EXPECT_EQ(out.n_faces(), sphere.n_faces());
}

TEST_F(ServiceTest, ClientRefusesDegreeZero) {
  // On the wire 0 means "the default degree"; a JobOptions degree of 0 is out of range.
  start();
  auto j = job(sphere_obj(1));
  j.options.degree = 0;
  client::RemeshClient c(client_options());
  try {
    c.submit(j);
    FAIL() << "degree 0 was sent";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("degree"), std::string::npos) << e.what();
  }
}

TEST_F(ServiceTest, TooLargeMeshIsRefusedBeforeTheUpload) {
  server::ServiceOptions so;
  so.max_mesh_bytes = 1000;
  start(so);
  const auto e = submit_error(job(sphere_obj(2)));
  EXPECT_EQ(e.code_name, "RESOURCE_EXHAUSTED");
  EXPECT_NE(e.message.find("total_bytes"), std::string::npos) << e.message;
  EXPECT_EQ(e.retry_after_ms, 0);  // a limit, not a full queue: do not retry
}

TEST_F(ServiceTest, MaxVerticesIsEnforced) {
  server::ServiceOptions so;
  so.max_vertices = 100;
  start(so);
  const auto e = submit_error(job(sphere_obj(2)));  // 162 vertices
  EXPECT_EQ(e.code_name, "RESOURCE_EXHAUSTED") << e.what();
}

TEST_F(ServiceTest, QueueFullIsResourceExhaustedWithRetryAfter) {
  std::atomic<int> started{0};
  server::ServiceOptions so;
  so.workers = 1;
  so.max_queue = 1;
  so.runner = slow_runner(&started);
  so.retry_after_ms = 250;
  start(so);
  const std::string mesh = sphere_obj(1);
  CancelToken cancel_a, cancel_b;
  auto run_cancelled = [&](const CancelToken* t) {
    client::RemeshClient c(client_options());
    try {
      c.submit(job(mesh), {}, t);
    } catch (const RemeshError& e) {
      return e.code_name;
    }
    return std::string("OK");
  };
  auto a = std::async(std::launch::async, run_cancelled, &cancel_a);
  ASSERT_TRUE(wait_for([&] { return started == 1; }));
  auto b = std::async(std::launch::async, run_cancelled, &cancel_b);
  ASSERT_TRUE(wait_for([&] { return server_->service().queue_depth() == 1; }));

  const auto t0 = Clock::now();
  const auto e = submit_error(job(mesh));
  EXPECT_LT(Clock::now() - t0, 2s);  // at once
  EXPECT_EQ(e.code_name, "RESOURCE_EXHAUSTED");
  EXPECT_EQ(e.retry_after_ms, 250);
  EXPECT_NE(e.message.find("queue full"), std::string::npos) << e.message;

  cancel_b.cancel();
  cancel_a.cancel();
  EXPECT_EQ(a.get(), "CANCELLED");
  EXPECT_EQ(b.get(), "CANCELLED");
}

/// Holds every job at its start until opened (or the job is cancelled), then runs the real
/// pipeline: admission is decided while nothing can finish, so the count of refused jobs
/// does not depend on timing.
struct Gate {
  std::mutex mu;
  std::condition_variable cv;
  bool open = false;
  int waiting = 0;
  void release() {
    {
      std::lock_guard lock(mu);
      open = true;
    }
    cv.notify_all();
  }
  int n_waiting() {
    std::lock_guard lock(mu);
    return waiting;
  }
  void wait(const CancelToken* cancel) {
    std::unique_lock lock(mu);
    ++waiting;
    while (!open) {
      if (cancel && cancel->is_cancelled()) {
        --waiting;
        throw Cancelled("gate: cancelled while held");
      }
      cv.wait_for(lock, 10ms);
    }
    --waiting;
  }
};

TEST_F(ServiceTest, EightConcurrentJobsOnTwoWorkersAndFourQueueSlots) {
  auto gate = std::make_shared<Gate>();
  server::ServiceOptions so;
  so.workers = 2;
  so.max_queue = 4;
  so.runner = [gate](TriMesh mesh, const pipeline::JobOptions& o,
                     const pipeline::ProgressCallback& progress, const CancelToken* cancel) {
    gate->wait(cancel);
    return pipeline::run_pipeline(std::move(mesh), o, progress, cancel);
  };
  start(so);
  struct Opener {  // never leave jobs held when an assertion fails
    std::shared_ptr<Gate> g;
    ~Opener() { g->release(); }
  } opener{gate};

  const std::string mesh = sphere_obj(3);  // 642 vertices
  constexpr int kJobs = 8;
  std::atomic<int> finished{0};
  std::vector<std::future<std::string>> jobs;
  for (int i = 0; i < kJobs; ++i)
    jobs.push_back(std::async(std::launch::async, [&] {
      auto o = client_options();
      o.retries = 0;
      o.timeout_s = 120;
      auto j = job(mesh);
      j.options.optimize_iterations = 2;
      std::string outcome;
      try {
        const auto r = client::RemeshClient(o).submit(j);
        outcome = io::decode_mesh(r.result, io::MeshFormat::obj).n_vertices() == 642u
                      ? "OK"
                      : "BAD_RESULT";
      } catch (const RemeshError& e) {
        outcome = e.code_name + (e.retry_after_ms > 0 ? "+retry" : "");
      }
      ++finished;
      return outcome;
    }));
  // Two jobs held by the workers, four queued, and the other two answered already: only then
  // may jobs finish.
  ASSERT_TRUE(wait_for(
      [&] {
        return gate->n_waiting() == 2 && server_->service().queue_depth() == 4 && finished == 2;
      },
      60000ms))
      << "held " << gate->n_waiting() << ", queued " << server_->service().queue_depth()
      << ", answered " << finished;
  gate->release();
  std::map<std::string, int> counts;
  for (auto& f : jobs) ++counts[f.get()];
  EXPECT_EQ(counts["RESOURCE_EXHAUSTED+retry"], 2);
  EXPECT_EQ(counts["OK"], 6);
  EXPECT_EQ(counts.size(), 2u) << "unexpected outcomes";
  EXPECT_TRUE(wait_for([&] { return server_->service().running_jobs() == 0; }));
}

TEST_F(ServiceTest, ClientRetriesWhenTheQueueIsFull) {
  std::atomic<int> started{0};
  server::ServiceOptions so;
  so.workers = 1;
  so.max_queue = 0;
  so.runner = slow_runner(&started);
  so.retry_after_ms = 50;
  start(so);
  const std::string mesh = sphere_obj(1);
  auto first = std::async(std::launch::async, [&] {
    auto j = job(mesh);
    j.options.optimize_iterations = 30;  // ~0.3 s
    return client::RemeshClient(client_options()).submit(j).attempts;
  });
  ASSERT_TRUE(wait_for([&] { return started == 1; }));
  auto o = client_options();
  o.retries = 20;
  o.backoff_ms = 50;
  o.max_backoff_ms = 100;
  auto j = job(mesh);
  j.options.optimize_iterations = 1;
  const auto r = client::RemeshClient(o).submit(j);
  EXPECT_GT(r.attempts, 1);
  EXPECT_EQ(first.get(), 1);
}

TEST_F(ServiceTest, CancelFreesTheWorker) {
  std::atomic<int> started{0};
  server::ServiceOptions so;
  so.workers = 1;
  so.runner = slow_runner(&started);
  start(so);
  const std::string mesh = sphere_obj(1);
  CancelToken cancel;
  client::RemeshClient c(client_options());
  int seen = 0;
  try {
    c.submit(job(mesh),
             [&](const pipeline::IterationMetrics&) {
               if (++seen == 3) cancel.cancel();
             },
             &cancel);
    FAIL() << "the job was not cancelled";
  } catch (const RemeshError& e) {
    EXPECT_EQ(e.code_name, "CANCELLED");
  }
  // The single worker is free again within an iteration or so: a new short job runs at once.
  const auto t0 = Clock::now();
  auto j = job(mesh);
  j.options.optimize_iterations = 2;
  const auto r = c.submit(j);
  EXPECT_EQ(r.queue_position, 0);
  EXPECT_LT(Clock::now() - t0, 2s);
  EXPECT_TRUE(wait_for([&] { return server_->service().running_jobs() == 0; }));
  ASSERT_TRUE(wait_for([&] { return logs().size() >= 2; }));
  EXPECT_NE(logs()[0].find("CANCELLED"), std::string::npos) << logs()[0];
}

TEST_F(ServiceTest, ClientDeadlineCancelsTheJob) {
  server::ServiceOptions so;
  so.workers = 1;
  so.runner = slow_runner();
  start(so);
  auto o = client_options();
  o.timeout_s = 0.3;
  const auto e = submit_error(job(sphere_obj(1)), o);
  EXPECT_EQ(e.code_name, "DEADLINE_EXCEEDED");
  EXPECT_TRUE(wait_for([&] { return server_->service().running_jobs() == 0; }, 2000ms));
}

TEST_F(ServiceTest, JobTimeLimitIsDeadlineExceeded) {
  server::ServiceOptions so;
  so.workers = 1;
  so.runner = slow_runner();
  so.job_time_limit_s = 0.3;
  start(so);
  const auto t0 = Clock::now();
  const auto e = submit_error(job(sphere_obj(1)));
  EXPECT_EQ(e.code_name, "DEADLINE_EXCEEDED");
  EXPECT_NE(e.message.find("time limit"), std::string::npos) << e.message;
  EXPECT_LT(Clock::now() - t0, 3s);

  // The job's own (smaller) limit applies too.
  server_->shutdown(100ms, 100ms);
  so.job_time_limit_s = 0;
  start(so);
  auto j = job(sphere_obj(1));
  j.time_limit_s = 0.2;
  EXPECT_EQ(submit_error(j).code_name, "DEADLINE_EXCEEDED");
}

TEST_F(ServiceTest, HealthAndServerInfo) {
  server::ServiceOptions so;
  so.workers = 2;
  so.max_queue = 3;
  so.max_iterations = 77;
  start(so, /*health_port=*/0);
  client::RemeshClient c(client_options());
  EXPECT_EQ(c.health(), "SERVING");
  EXPECT_EQ(c.health(""), "SERVING");
  EXPECT_EQ(c.health("no.such.Service"), "SERVICE_UNKNOWN");
  const auto info = c.info();
  EXPECT_FALSE(info.version.empty());
  EXPECT_EQ(info.workers, 2);
  EXPECT_EQ(info.queue_capacity, 3);
  EXPECT_EQ(info.queue_depth, 0);
  EXPECT_EQ(info.max_iterations, 77);
  EXPECT_FALSE(info.auth_required);
  EXPECT_NE(std::find(info.input_formats.begin(), info.input_formats.end(), "draco"),
            info.input_formats.end());

  // The plaintext health-only listener answers too.
  ASSERT_GT(server_->health_port(), 0);
  auto ho = client_options();
  ho.server = "127.0.0.1:" + std::to_string(server_->health_port());
  EXPECT_EQ(client::RemeshClient(ho).health(), "SERVING");
  server_->set_serving(false);
  EXPECT_EQ(c.health(), "NOT_SERVING");
  EXPECT_EQ(client::RemeshClient(ho).health(), "NOT_SERVING");
}

TEST_F(ServiceTest, AuthTokenRequiredWhenConfigured) {
  server::ServiceOptions so;
  so.auth_token = "s3cret";
  start(so);
  const std::string mesh = sphere_obj(1);
  const auto e = submit_error(job(mesh));
  EXPECT_EQ(e.code_name, "UNAUTHENTICATED");
  auto bad = client_options();
  bad.auth_token = "wrong";
  EXPECT_EQ(submit_error(job(mesh), bad).code_name, "UNAUTHENTICATED");
  EXPECT_THROW(client::RemeshClient(bad).info(), RemeshError);
  // Health needs no token (probes).
  EXPECT_EQ(client::RemeshClient(client_options()).health(), "SERVING");

  auto good = client_options();
  good.auth_token = "s3cret";
  client::RemeshClient c(good);
  EXPECT_FALSE(c.submit(job(mesh)).result.empty());
  EXPECT_TRUE(c.info().auth_required);
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST_F(ServiceTest, TlsWithBearerToken) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("remesh-tls-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string cmd =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " + (dir / "key.pem").string() +
      " -out " + (dir / "cert.pem").string() + " >/dev/null 2>&1";
  if (std::system(cmd.c_str()) != 0) GTEST_SKIP() << "openssl is not available";
  const std::string cert = slurp(dir / "cert.pem"), key = slurp(dir / "key.pem");
  std::filesystem::remove_all(dir);
  server::ServiceOptions so;
  so.auth_token = "tls-token";
  start(so, -1, cert, key);
  auto o = client_options();
  o.tls_root_pem = cert;
  o.auth_token = "tls-token";
  client::RemeshClient c(o);
  EXPECT_TRUE(c.info().tls);
  EXPECT_FALSE(c.submit(job(sphere_obj(1))).result.empty());
  // Plaintext against the TLS port fails; TLS without the token is refused.
  EXPECT_THROW(client::RemeshClient(client_options()).info(), RemeshError);
  o.auth_token.clear();
  EXPECT_EQ(submit_error(job(sphere_obj(1)), o).code_name, "UNAUTHENTICATED");
}

TEST_F(ServiceTest, BadJobDoesNotAffectAConcurrentGoodOne) {
  server::ServiceOptions so;
  so.workers = 2;
  start(so);
  const std::string good = sphere_obj(3);
  const std::string bad = "v 0 0 0\nv 1 0 0\nf 1 2 3\n";  // index out of range
  for (int round = 0; round < 3; ++round) {
    auto g = std::async(std::launch::async, [&] {
      return client::RemeshClient(client_options()).submit(job(good));
    });
    auto b = std::async(std::launch::async, [&] { return submit_error(job(bad)); });
    const auto be = b.get();
    EXPECT_EQ(be.code_name, "INVALID_ARGUMENT") << be.what();
    const auto gr = g.get();
    EXPECT_EQ(gr.history.front().vertices, 642);
  }
  EXPECT_EQ(client::RemeshClient(client_options()).health(), "SERVING");
}

TEST_F(ServiceTest, RunnerBugIsInternalAndServerSurvives) {
  server::ServiceOptions so;
  so.runner = [](TriMesh, const pipeline::JobOptions&, const pipeline::ProgressCallback&,
                 const CancelToken*) -> pipeline::JobResult {
    throw std::logic_error("boom");
  };
  start(so);
  const auto e = submit_error(job(sphere_obj(1)));
  EXPECT_EQ(e.code_name, "INTERNAL");
  EXPECT_NE(e.message.find("boom"), std::string::npos);
  EXPECT_EQ(client::RemeshClient(client_options()).health(), "SERVING");
}

TEST_F(ServiceTest, ProtocolErrorsAreInvalidArgument) {
  start();
  // Declared size larger than what is sent: the client library never does this, so build the
  // mismatch by sending an empty mesh (total_bytes = 0).
  const auto e = submit_error(job(""));
  EXPECT_EQ(e.code_name, "INVALID_ARGUMENT");
  EXPECT_NE(e.message.find("total_bytes"), std::string::npos) << e.message;
  auto j = job(sphere_obj(1));
  j.input_format = "msh";
  EXPECT_EQ(submit_error(j).code_name, "INVALID_ARGUMENT");
}

TEST_F(ServiceTest, GracefulShutdownLetsRunningJobsFinish) {
  std::atomic<int> started{0};
  server::ServiceOptions so;
  so.workers = 1;
  so.runner = slow_runner(&started);
  start(so);
  auto j = job(sphere_obj(1));
  j.options.optimize_iterations = 30;  // ~0.3 s
  auto running = std::async(std::launch::async,
                            [&] { return client::RemeshClient(client_options()).submit(j); });
  ASSERT_TRUE(wait_for([&] { return started == 1; }));
  server_->shutdown(5000ms, 1000ms);
  const auto r = running.get();
  EXPECT_EQ(r.history.size(), 30u);
  EXPECT_FALSE(r.result.empty());
}

}  // namespace
}  // namespace remesh

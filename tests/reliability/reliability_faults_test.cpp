// Fault tests against the real remesh-server binary: clients killed mid-upload and
// mid-download, a client that stops reading (server memory bounded, worker released), the
// server killed mid-job (UNAVAILABLE) and restarted on the same port (`remesh-client submit
// --retries N` gets through), and the harness's own children dying with it.
#include "tests/reliability/reliability_support.h"

namespace remesh::reliability {
namespace {

constexpr auto kObj = v1::MESH_FORMAT_OBJ;

// ---- faults ----------------------------------------------------------------------------------

/// Waits until `file` (a peer's stdout) has a line starting with `prefix`.
bool wait_line(const std::filesystem::path& file, const std::string& prefix,
               std::chrono::milliseconds timeout = kSlow * 15000ms) {
  return wait_until([&] { return test_support::slurp(file).rfind(prefix, 0) == 0; }, timeout);
}

client::ServerInfo info_of(const ServerProcess& s) {
  return client::RemeshClient(client_options(s.address())).info();
}

bool idle(const ServerProcess& s) {
  const auto i = info_of(s);
  return i.running_jobs == 0 && i.queue_depth == 0;
}

/// Vertices of big_obj(): 40962 (level 6), 10242 (level 5) in sanitizer builds.
constexpr int kBigLevel = test_support::kSanitized ? 5 : 6;
const std::string kBigVertices = test_support::kSanitized ? "10242" : "40962";

/// A 40962-vertex sphere with a vertex normal per vertex (~5 MB of OBJ; 10242 vertices and
/// ~1.3 MB in sanitizer builds, still far more than a 64 KiB stream window).
std::string big_obj() {
  const TriMesh sphere = shapes::icosphere(kBigLevel);
  std::string mesh = obj_of(sphere);
  for (const auto v : sphere.vertices()) {
    const Vec3 n = sphere.point(v).normalized();
    mesh += "vn " + std::to_string(n.x()) + " " + std::to_string(n.y()) + " " + std::to_string(n.z()) + "\n";
  }
  return mesh;
}

class FaultTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (HasFailure() && server_)
      std::cerr << "server " << (server_->running() ? "running" : "gone") << ", its log:\n"
                << server_->log();
  }
  void start(std::vector<std::string> flags = {"--workers", "1"}) {
    server_ = std::make_unique<ServerProcess>(server_bin(), std::move(flags), dir_.path());
    server_->start();
  }
  /// Starts reliability_peer MODE against the server with `mesh`; its stdout in NAME.out.
  std::unique_ptr<Process> peer(const std::string& mode, const std::string& mesh, const std::string& name) {
    test_support::write_file(dir_ / (name + ".mesh"), mesh);
    return std::make_unique<Process>(
        std::vector<std::string>{peer_bin(), mode, server_->address(), (dir_ / (name + ".mesh")).string(), "obj"},
        dir_ / (name + ".out"), dir_ / (name + ".err"));
  }
  std::string peer_out(const std::string& name) { return test_support::slurp(dir_ / (name + ".out")); }
  std::string peer_err(const std::string& name) { return test_support::slurp(dir_ / (name + ".err")); }

  TempDir dir_{"remesh-fault"};
  std::unique_ptr<ServerProcess> server_;
};

// The harness's children die with the process that started them, also when it is SIGKILLed
// (ctest's timeout): no orphaned remesh-server after an interrupted run.
TEST_F(FaultTest, HarnessChildrenDieWithTheirParent) {
  Process p({peer_bin(), "hold-child", "/bin/sleep", "600", "-"}, dir_ / "hold.out",
            dir_ / "hold.err");
  ASSERT_TRUE(wait_line(dir_ / "hold.out", "CHILD")) << test_support::slurp(dir_ / "hold.err");
  const std::string line = test_support::slurp(dir_ / "hold.out");
  const pid_t child = std::stoi(line.substr(line.find(' ') + 1));
  ASSERT_GT(child, 0);
  auto alive = [&] {  // a zombie (state Z) waiting for its new parent's wait counts as dead
    std::ifstream stat("/proc/" + std::to_string(child) + "/stat");
    std::string pid, comm, state;
    return static_cast<bool>(stat >> pid >> comm >> state) && state != "Z";
  };
  EXPECT_TRUE(alive());
  p.signal(SIGKILL);
  EXPECT_EQ(p.exit_code(5s), -SIGKILL);
  const auto until = std::chrono::steady_clock::now() + 5s;
  while (alive() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(10ms);
  EXPECT_FALSE(alive()) << "pid " << child << " outlived its parent";
  if (alive()) ::kill(child, SIGKILL);
}

TEST_F(FaultTest, ClientKilledMidUploadCancelsTheStreamAndNothingRuns) {
  start();
  auto p = peer("upload-stall", big_obj(), "up");
  ASSERT_TRUE(wait_line(dir_ / "up.out", "UPLOADING")) << peer_err("up");
  EXPECT_TRUE(server_->job_lines().empty());
  p->signal(SIGKILL);
  EXPECT_EQ(p->exit_code(5s), -SIGKILL);
  ASSERT_TRUE(server_->wait_job_lines(1)) << server_->log();
  const auto line = server_->job_lines()[0];
  EXPECT_EQ(json_field(line, "status"), "CANCELLED") << line;
  EXPECT_EQ(json_field(line, "vertices_in"), "0") << line;
  EXPECT_EQ(line.find("\"run_s\""), std::string::npos) << line;
  EXPECT_TRUE(idle(*server_));
  expect_server_still_serving(*server_);
}

TEST_F(FaultTest, ClientKilledMidDownloadReleasesTheJob) {
  start();
  auto p = peer("download-stall", big_obj(), "down");
  ASSERT_TRUE(wait_line(dir_ / "down.out", "DOWNLOADING")) << peer_err("down");
  p->signal(SIGKILL);
  EXPECT_EQ(p->exit_code(5s), -SIGKILL);
  ASSERT_TRUE(server_->wait_job_lines(1, kSlow * 10s)) << server_->log();
  const auto line = server_->job_lines()[0];
  // The result was computed, but not delivered: the log must not claim success.
  EXPECT_EQ(json_field(line, "status"), "CANCELLED") << line;
  EXPECT_EQ(json_field(line, "vertices_in"), kBigVertices) << line;
  EXPECT_TRUE(wait_until([&] { return idle(*server_); }, kSlow * 5s));
  expect_server_still_serving(*server_);
}

// The same two faults through the raw API in-process: TryCancel mid-upload and mid-download.
TEST_F(FaultTest, StreamCancelledMidUploadOrMidDownloadFreesTheWorker) {
  start();
  const std::string mesh = big_obj();
  // A slow reader's transport (as reliability_peer): a 64 KiB window that does not grow, so the
  // server cannot hand the whole 4 MB result to the transport before the cancel.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  args.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 64 << 10);
  auto channel = grpc::CreateCustomChannel(server_->address(), grpc::InsecureChannelCredentials(), args);
  auto stub = v1::Remesher::NewStub(channel);
  for (const bool mid_download : {false, true}) {
    SCOPED_TRACE(mid_download ? "mid-download" : "mid-upload");
    grpc::ClientContext ctx;
    ctx.set_deadline(std::chrono::system_clock::now() + kSlow * 30s);
    auto stream = stub->Remesh(&ctx);
    const auto msgs = job_messages(spec_of(kObj), mesh);
    const size_t n = mid_download ? msgs.size() : msgs.size() / 2;
    for (size_t i = 0; i < n; ++i) ASSERT_TRUE(stream->Write(msgs[i]));
    if (mid_download) {
      ASSERT_TRUE(stream->WritesDone());
      v1::RemeshEvent ev;
      bool chunk = false;
      while (!chunk && stream->Read(&ev)) chunk = ev.event_case() == v1::RemeshEvent::kResultChunk;
      ASSERT_TRUE(chunk);
    }
    ctx.TryCancel();
    v1::RemeshEvent ev;
    while (stream->Read(&ev)) {
    }
    EXPECT_EQ(stream->Finish().error_code(), Code::CANCELLED);
  }
  ASSERT_TRUE(server_->wait_job_lines(2, kSlow * 10s)) << server_->log();
  for (const auto& l : server_->job_lines()) EXPECT_EQ(json_field(l, "status"), "CANCELLED") << l;
  EXPECT_TRUE(wait_until([&] { return idle(*server_); }, kSlow * 5s));
  expect_server_still_serving(*server_);
}

// Clients that send a job and never read: each job still runs and releases its worker (a next
// job runs on the single worker), and the server holds at most each stalled stream's result.
TEST_F(FaultTest, ClientsThatStopReadingDoNotHoldTheWorkerOrGrowMemory) {
  start();
  const std::string mesh = big_obj();
  // Warm up with one job of the same size, so the baseline includes the allocator's pools.
  {
    client::RemeshClient c(client_options(server_->address()));
    EXPECT_EQ(c.submit(obj_job(mesh)).history.front().vertices, std::stoi(kBigVertices));
  }
  const long rss0 = server_->rss_kb();
  constexpr int kStalled = 4;
  std::vector<std::unique_ptr<Process>> peers;
  long peak = rss0;
  for (int i = 0; i < kStalled; ++i) {
    const std::string name = "noread" + std::to_string(i);
    peers.push_back(peer("no-read", mesh, name));
    ASSERT_TRUE(wait_line(dir_ / (name + ".out"), "SENT")) << peer_err(name);
    // The job is decoded, run and encoded; its worker is free although nothing is read.
    ASSERT_TRUE(wait_until([&] { return idle(*server_); }, kSlow * 15s))
        << "worker held by a non-reading client";
    peak = std::max(peak, server_->rss_kb());
  }
  // The single worker is free: a job from another client runs now.
  const auto t0 = Clock::now();
  expect_server_still_serving(*server_);
  EXPECT_LT(Clock::now() - t0, kSlow * 10s);
  peak = std::max(peak, server_->rss_kb());
  // Each stalled stream keeps its ~2.5 MB result (and gRPC's buffers): bounded per stream.
  if (!test_support::kSanitized) {
    EXPECT_LT(peak - rss0, kStalled * 24 * 1024)
      << "server RSS grew from " << rss0 << " to " << peak << " KiB with " << kStalled
      << " stalled streams";
  }
  RecordProperty("rss_kb_before", static_cast<int>(rss0));
  RecordProperty("rss_kb_peak", static_cast<int>(peak));
  for (auto& p : peers) p->signal(SIGKILL);
  // Once the clients are gone their streams end (no result was delivered).
  ASSERT_TRUE(server_->wait_job_lines(1 + 2 + kStalled, kSlow * 10s)) << server_->log();
  int cancelled = 0;
  for (const auto& l : server_->job_lines())
    if (json_field(l, "tag").rfind("peer-no-read", 0) == 0) {
      EXPECT_EQ(json_field(l, "status"), "CANCELLED") << l;
      ++cancelled;
    }
  EXPECT_EQ(cancelled, kStalled);
  expect_server_still_serving(*server_);
}

/// A job that runs for a while: `steps` mean-curvature-flow steps (~10 ms each in a Release
/// build) on a 642-vertex sphere.
client::Job slow_job(int steps) {
  auto j = obj_job(sphere_obj(3));
  j.options.evolve_dt = 0.0005;
  j.options.evolve_time = steps * j.options.evolve_dt;
  return j;
}

TEST_F(FaultTest, ServerKilledMidJobGivesUnavailable) {
  start();
  auto fut = std::async(std::launch::async, [&] {
    try {
      client::RemeshClient(client_options(server_->address())).submit(slow_job(400));
      return std::string("OK");
    } catch (const client::RemeshError& e) {
      return e.code_name;
    }
  });
  ASSERT_TRUE(wait_until([&] { return info_of(*server_).running_jobs == 1; }, kSlow * 10s));
  server_->kill();  // SIGKILL
  ASSERT_EQ(fut.wait_for(10s), std::future_status::ready);
  EXPECT_EQ(fut.get(), "UNAVAILABLE");
}

TEST_F(FaultTest, CliRetriesWithBackoffUntilTheRestartedServerRunsTheJob) {
  start();
  test_support::write_file(dir_ / "in.obj", sphere_obj(3));
  const int steps = test_support::kSanitized ? 20 : 100;  // ~1 s either way
  Process cli({client_bin(), "submit", (dir_ / "in.obj").string(), (dir_ / "out.obj").string(),
               "--server", server_->address(), "--retries", "10", "--quiet", "--evolve",
               std::to_string(steps * 0.0005), "--dt", "0.0005"},
              {}, dir_ / "cli.err");
  ASSERT_TRUE(wait_until([&] { return info_of(*server_).running_jobs == 1; }, kSlow * 10s))
      << test_support::slurp(dir_ / "cli.err");
  server_->kill();  // SIGKILL mid-job
  std::this_thread::sleep_for(500ms);  // the CLI sees UNAVAILABLE and backs off meanwhile
  EXPECT_TRUE(cli.running()) << "the CLI gave up: " << test_support::slurp(dir_ / "cli.err");
  server_->restart();  // same port
  EXPECT_EQ(cli.exit_code(kSlow * 20s), 0) << test_support::slurp(dir_ / "cli.err");
  EXPECT_EQ(io::decode_mesh(test_support::slurp(dir_ / "out.obj"), io::MeshFormat::obj).n_vertices(), 642u);
  // The restarted server ran the retried job.
  ASSERT_TRUE(server_->wait_job_lines(1)) << server_->log();
  const auto line = server_->job_lines().back();
  EXPECT_EQ(json_field(line, "status"), "OK") << line;
  EXPECT_THAT(json_field(line, "tag"), HasSubstr("in.obj"));
  EXPECT_THAT(json_field(line, "stages"), HasSubstr("evolve:" + std::to_string(steps)));
}

}  // namespace
}  // namespace remesh::reliability

// Worker isolation against the real remesh-server binary: every job runs in a worker process of
// its own, so a worker made to crash (SIGSEGV, abort), to allocate past --job-memory-limit, or
// to hang past its time limit fails only its own job, with its own status, while other jobs run
// beside it and finish with the same bytes as alone; the server answers SERVING afterwards.
// The faults come from the test-only hooks that --enable-test-faults turns on (JobSpec
// client_tag "fault:segv|abort|alloc|hang|linger", honoured by remesh-worker).
#include <sys/wait.h>

#include <filesystem>
#include <fstream>

#include "tests/reliability/reliability_support.h"

namespace remesh::reliability {
namespace {

class IsolationTest : public ::testing::Test {
 protected:
  void TearDown() override {
    if (HasFailure() && server_)
      std::cerr << "server " << (server_->running() ? "running" : "gone") << ", its log:\n"
                << server_->log();
  }
  void start(std::vector<std::string> flags) {
    server_ = std::make_unique<ServerProcess>(server_bin(), std::move(flags), dir_.path());
    server_->start();
  }
  client::RemeshClient client() { return client::RemeshClient(client_options(server_->address())); }

  /// A real job: the cow (2930 vertices), 3 optimization iterations, as the CLI would send it.
  static client::Job good_job() {
    client::Job j = obj_job(test_support::slurp(std::string(REMESH_REAL_DATA) + "/spot.obj"));
    j.options.optimize_iterations = 3;
    return j;
  }
  static client::Job fault_job(const std::string& tag, double time_limit_s = 0) {
    client::Job j = obj_job(sphere_obj(2));
    j.options.optimize_iterations = 2;
    j.tag = tag;
    j.time_limit_s = time_limit_s;
    return j;
  }
  /// Submits `job`; the error's code and message, or OK and the result.
  static std::pair<Code, std::string> outcome(client::RemeshClient& c, const client::Job& job) {
    try {
      return {Code::OK, c.submit(job).result};
    } catch (const client::RemeshError& e) {
      return {static_cast<Code>(e.code), e.message};
    }
  }

  TempDir dir_{"isolation"};
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(IsolationTest, CrashesOomAndHangsFailOnlyTheirOwnJob) {
  const bool limit_memory = !test_support::kSanitized;  // sanitizers reserve terabytes of VM
  std::vector<std::string> flags{"--workers", "5", "--enable-test-faults"};
  if (limit_memory) flags.insert(flags.end(), {"--job-memory-limit", "768"});
  start(flags);
  auto c = client();
  const auto alone = outcome(c, good_job());
  ASSERT_EQ(alone.first, Code::OK) << alone.second;

  // Two good jobs beside four faulty ones, all at once on five workers (one waits).
  std::vector<std::pair<std::string, client::Job>> jobs{
      {"good-1", good_job()},
      {"segv", fault_job("fault:segv")},
      {"abort", fault_job("fault:abort")},
      {"hang", fault_job("fault:hang", 2.0 * kSlow)},
      {"good-2", good_job()}};
  if (limit_memory) jobs.emplace_back("alloc", fault_job("fault:alloc"));
  std::vector<std::future<std::pair<Code, std::string>>> futures;
  for (const auto& [name, job] : jobs)
    futures.push_back(std::async(std::launch::async, [&, job = job] {
      auto cc = client();
      return outcome(cc, job);
    }));
  std::map<std::string, std::pair<Code, std::string>> got;
  for (size_t i = 0; i < jobs.size(); ++i) got[jobs[i].first] = futures[i].get();

  EXPECT_EQ(got["good-1"].first, Code::OK) << got["good-1"].second;
  EXPECT_EQ(got["good-2"].first, Code::OK) << got["good-2"].second;
  EXPECT_TRUE(got["good-1"].second == alone.second) << "a job beside faults gave other bytes";
  EXPECT_TRUE(got["good-2"].second == alone.second) << "a job beside faults gave other bytes";
  EXPECT_EQ(got["segv"].first, Code::INTERNAL) << got["segv"].second;
  EXPECT_THAT(got["segv"].second, HasSubstr("worker process died of signal 11 (SIGSEGV)"));
  EXPECT_EQ(got["abort"].first, Code::INTERNAL) << got["abort"].second;
  EXPECT_THAT(got["abort"].second, HasSubstr("SIGABRT"));
  EXPECT_EQ(got["hang"].first, Code::DEADLINE_EXCEEDED) << got["hang"].second;
  EXPECT_THAT(got["hang"].second, HasSubstr("killed"));
  if (limit_memory) {
    EXPECT_EQ(got["alloc"].first, Code::RESOURCE_EXHAUSTED) << got["alloc"].second;
    EXPECT_THAT(got["alloc"].second, HasSubstr("memory limit"));
  }
  expect_server_still_serving(*server_);
  // Every job's worker was reaped: once idle, the server's children are only the workers that
  // wait for the next jobs (one per pool thread), none of them a zombie.
  auto children = [&] {
    std::vector<std::string> pids;
    const std::string task = "/proc/" + std::to_string(server_->pid()) + "/task";
    for (const auto& t : std::filesystem::directory_iterator(task)) {
      std::ifstream in(t.path() / "children");
      for (std::string pid; in >> pid;) pids.push_back(pid);
    }
    return pids;
  };
  EXPECT_TRUE(wait_until([&] {
    const auto pids = children();
    if (pids.size() > 5) return false;
    for (const auto& pid : pids) {
      std::ifstream stat("/proc/" + pid + "/stat");
      std::string line;
      std::getline(stat, line);
      const auto close = line.rfind(')');
      if (close != std::string::npos && close + 2 < line.size() && line[close + 2] == 'Z') return false;
    }
    return true;
  }, kSlow * 5000ms)) << children().size() << " child processes: worker processes left behind";
}

TEST_F(IsolationTest, AWorkerThatLingersAfterItsAnswerIsKilledAndTheAnswerKept) {
  // "fault:linger": the worker sends its whole answer, then stays instead of exiting. The
  // client gets the same bytes as a normal job, well before the job's time limit, and the one
  // pool thread is free again for the next job.
  start({"--workers", "1", "--enable-test-faults"});
  auto c = client();
  const auto normal = outcome(c, fault_job(""));
  ASSERT_EQ(normal.first, Code::OK) << normal.second;
  const double limit_s = 15.0 * kSlow;
  const auto t0 = std::chrono::steady_clock::now();
  const auto lingered = outcome(c, fault_job("fault:linger", limit_s));
  const std::chrono::duration<double> took = std::chrono::steady_clock::now() - t0;
  EXPECT_EQ(lingered.first, Code::OK) << lingered.second;
  EXPECT_TRUE(lingered.second == normal.second) << "the lingering worker's answer was not kept";
  EXPECT_LT(took.count(), limit_s / 2) << "the answer waited for the job's time limit";
  const auto after = outcome(c, fault_job(""));
  EXPECT_EQ(after.first, Code::OK) << after.second;
  expect_server_still_serving(*server_);
}

TEST_F(IsolationTest, EveryCorpusGltfEndsWithItsOwnStatusAndTheServerStays) {
  // The glTF files that independent tools wrote (tests/data/gltf): each is remeshed, or refused
  // with INVALID_ARGUMENT (the file without triangles; the .gltf whose buffers are other files),
  // and the server serves on.
  start({"--workers", "2"});
  auto c = client();
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(REMESH_REAL_DATA) + "/gltf")) {
    const std::string name = entry.path().filename().string();
    const std::string ext = entry.path().extension().string();
    if (ext != ".glb" && ext != ".gltf") continue;
    ++files;
    client::Job j;
    j.mesh = test_support::slurp(entry.path());
    j.input_format = "glb";
    j.output_format = "obj";
    j.options.optimize_iterations = 1;
    const auto r = outcome(c, j);
    const bool refuse = name == "points_lines_only.glb" || name == "external.gltf";
    EXPECT_EQ(r.first, refuse ? Code::INVALID_ARGUMENT : Code::OK)
        << name << ": " << (r.first == Code::OK ? "ok" : r.second);
    if (r.first == Code::OK) {
      EXPECT_GT(io::decode_mesh(r.second, io::MeshFormat::obj).n_faces(), 0u) << name;
    }
  }
  EXPECT_GE(files, 20);
  expect_server_still_serving(*server_);
}

TEST_F(IsolationTest, FaultTagsAreOrdinaryTagsWithoutTheTestFlag) {
  start({"--workers", "1"});
  auto c = client();
  const auto r = outcome(c, fault_job("fault:segv"));
  EXPECT_EQ(r.first, Code::OK) << r.second;
  expect_server_still_serving(*server_);
}

TEST_F(IsolationTest, AMissingWorkerBinaryIsRefusedAtStart) {
  test_support::Process p({server_bin(), "--listen", "127.0.0.1:0", "--worker-binary",
                           (dir_ / "no-such-worker").string()},
                          {}, dir_ / "missing.log");
  ASSERT_TRUE(wait_until([&] { return !p.running(); }, kSlow * 10000ms));
  EXPECT_THAT(test_support::slurp(dir_ / "missing.log"), HasSubstr("is not an executable"));
}

}  // namespace
}  // namespace remesh::reliability

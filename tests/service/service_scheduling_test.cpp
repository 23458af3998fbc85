// Service tests of scheduling: queue admission, concurrency on the worker pool, retries,
// cancellation, deadlines, job time limits and graceful shutdown, against a real server
// in-process on 127.0.0.1:0 (fixture: service_support.h).
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "remesh/v1/remesh.grpc.pb.h"
#include "service_support.h"

namespace remesh::service_test {
namespace {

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

TEST_F(ServiceTest, OverLimitJobIsRefusedBeforeItTakesAQueueSlot) {
  // The worker is busy and the one queue slot is free: a mesh over max_vertices must be
  // refused at once (RESOURCE_EXHAUSTED naming max_vertices) without entering the queue.
  // Before, it was decoded by a worker only: it waited in the queue, and under TSan with 32
  // clients (load_soak_short) it ended DEADLINE_EXCEEDED instead.
  std::atomic<int> started{0};
  server::ServiceOptions so;
  so.workers = 1;
  so.max_queue = 1;
  so.max_vertices = 100;
  so.runner = slow_runner(&started);
  start(so);
  CancelToken cancel_a;
  auto a = std::async(std::launch::async, [&] {
    client::RemeshClient c(client_options());
    try {
      c.submit(job(sphere_obj(0)), {}, &cancel_a);  // 12 vertices: admitted, held
    } catch (const RemeshError& e) {
      return e.code_name;
    }
    return std::string("OK");
  });
  ASSERT_TRUE(wait_for([&] { return started == 1; }));
  const auto t0 = Clock::now();
  const auto e = submit_error(job(sphere_obj(2)));  // 162 vertices
  EXPECT_LT(Clock::now() - t0, 2s);
  EXPECT_EQ(e.code_name, "RESOURCE_EXHAUSTED");
  EXPECT_NE(e.message.find("max_vertices"), std::string::npos) << e.message;
  EXPECT_EQ(server_->service().queue_depth(), 0);  // it never took the slot
  cancel_a.cancel();
  EXPECT_EQ(a.get(), "CANCELLED");
}

TEST_F(ServiceTest, UploadIsAcceptedBeforeItsDecodeAndOtherCallsAnswerDuringIt) {
  // The reaction that sees the end of an upload only checks it and queues the job; the decode
  // runs on the pool thread (docs/ARCHITECTURE.md §6). So the Accepted event of a large upload
  // reaches the client with most of a decode still to come, and Info and Health, called only
  // then, are answered while it runs. The runner is called once the input is decoded: it marks
  // the end of the decode. The bound is relative to a decode of the same bytes in the test
  // (with the decode in the reaction, the job was queued decoded and the runner started a few
  // milliseconds after Accepted). The runner reports the decoded size and returns a small mesh,
  // so that no large result has to be encoded and streamed back.
  std::atomic<bool> decoded{false};
  std::atomic<Clock::rep> decoded_at{0};
  server::ServiceOptions so;
  so.workers = 1;
  so.runner = [&decoded, &decoded_at](TriMesh mesh, const pipeline::JobOptions&,
                                      const pipeline::ProgressCallback& progress,
                                      const CancelToken*) {
    decoded_at = Clock::now().time_since_epoch().count();
    decoded = true;
    pipeline::JobResult r;
    pipeline::IterationMetrics m;
    m.stage = "input";
    m.vertices = static_cast<int64_t>(mesh.n_vertices());
    m.faces = static_cast<int64_t>(mesh.n_faces());
    if (progress) progress(m);
    r.history.push_back(m);
    r.summary = m;
    r.summary.stage = "summary";
    r.mesh = shapes::icosphere(0);
    return r;
  };
  start(so);
  // 163,842 vertices with a normal each (read past): about 24 MB of OBJ.
  const TriMesh sphere = shapes::icosphere(7);
  const auto nv = static_cast<int64_t>(sphere.n_vertices());
  std::string mesh = io::encode_mesh(sphere, io::MeshFormat::obj);
  char buf[96];
  for (const auto v : sphere.vertices()) {
    const Vec3 n = sphere.point(v).normalized();
    const int k = std::snprintf(buf, sizeof buf, "vn %.9f %.9f %.9f\n", n.x(), n.y(), n.z());
    mesh.append(buf, static_cast<size_t>(k));
  }
  ASSERT_GT(mesh.size(), 20u << 20);
  auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
  const auto d0 = Clock::now();
  {
    io::DecodeOptions d;
    d.repair = true;  // as the job decodes it (JobOptions::repair is on by default)
    ASSERT_EQ(static_cast<int64_t>(io::decode_mesh(mesh, io::MeshFormat::obj, d).n_vertices()), nv);
  }
  const double decode_ms = ms(Clock::now() - d0);

  // The job on a raw stream, to see when Accepted comes.
  auto stub = v1::Remesher::NewStub(grpc::CreateChannel(
      "127.0.0.1:" + std::to_string(server_->port()), grpc::InsecureChannelCredentials()));
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + 300s);
  auto stream = stub->Remesh(&ctx);
  v1::RemeshRequest req;
  req.mutable_spec()->set_input_format(v1::MESH_FORMAT_OBJ);
  req.mutable_spec()->set_total_bytes(mesh.size());
  ASSERT_TRUE(stream->Write(req));
  constexpr size_t kChunk = 1u << 20;
  for (size_t at = 0; at < mesh.size(); at += kChunk) {
    req.Clear();
    req.set_mesh_chunk(mesh.substr(at, kChunk));
    ASSERT_TRUE(stream->Write(req));
  }
  ASSERT_TRUE(stream->WritesDone());
  v1::RemeshEvent ev;
  ASSERT_TRUE(stream->Read(&ev));
  const auto accepted = Clock::now();
  const bool decoded_at_acceptance = decoded;
  ASSERT_TRUE(ev.has_accepted()) << ev.ShortDebugString();
  client::RemeshClient c(client_options());
  const auto info = c.info();
  const std::string health = c.health();
  const auto answered = Clock::now();
  const bool decoded_when_answered = decoded;

  int64_t input_vertices = -1, summary_vertices = -1;
  uint64_t result_bytes = 0, declared_result_bytes = 0;
  while (stream->Read(&ev)) {
    if (ev.has_metrics() && input_vertices < 0) input_vertices = ev.metrics().vertices();
    if (ev.has_result_header()) declared_result_bytes = ev.result_header().total_bytes();
    if (ev.has_result_chunk()) result_bytes += ev.result_chunk().size();
    if (ev.has_summary()) summary_vertices = ev.summary().metrics().vertices();
  }
  const grpc::Status status = stream->Finish();
  const auto decode_end = Clock::time_point(Clock::duration(decoded_at.load()));
  std::printf("a decode of %.1f MB takes %.0f ms; after Accepted, Info and Health were answered in "
              "%.1f ms and the job's decode ended in %.0f ms\n",
              mesh.size() / 1e6, decode_ms, ms(answered - accepted), ms(decode_end - accepted));
  ASSERT_TRUE(status.ok()) << status.error_message();
  EXPECT_FALSE(decoded_at_acceptance) << "the job was accepted only after its decode";
  EXPECT_GT(ms(decode_end - accepted), decode_ms / 4)
      << "the decode was (mostly) over when Accepted came: the reaction waited for it";
  EXPECT_FALSE(decoded_when_answered)
      << "Info and Health were answered only after the decode (in " << ms(answered - accepted)
      << " ms; the decode ended " << ms(decode_end - accepted) << " ms after Accepted)";
  EXPECT_EQ(info.running_jobs + info.queue_depth, 1);
  EXPECT_EQ(health, "SERVING");
  // Nothing was lost on the way: every vertex reached the decoder, the whole result came back.
  EXPECT_EQ(input_vertices, nv);
  EXPECT_EQ(summary_vertices, nv);
  EXPECT_GT(result_bytes, 0u);
  EXPECT_EQ(result_bytes, declared_result_bytes);
}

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
}  // namespace remesh::service_test

// Service tests: a real server in-process on 127.0.0.1:0 (docs/STYLE.md §4.11), driven by the
// real client library: results, formats, size limits, health, auth, TLS and isolation of
// bad jobs. Scheduling (queue, cancellation, deadlines, shutdown): service_scheduling_test.cpp.
#include <gtest/gtest.h>

#include "core/pipeline/stages.h"
#include "core/refine/high_order_io.h"
#include "server/job_spec.h"
#include "service_support.h"

namespace remesh::service_test {
namespace {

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

// Two icospheres, the second moved by half a radius: they cross along a circle, so the input
// (and the output) has intersecting face pairs. The submitted job's input and summary
// records carry the same self_intersections as the same job run in-process; the iteration
// records carry none.
TEST_F(ServiceTest, SelfIntersectionsMatchTheInProcessRun) {
  start();
  const std::string one = sphere_obj(2);
  std::string mesh = one;
  const int nv = 162;
  std::istringstream lines(one);
  char buf[160];
  for (std::string line; std::getline(lines, line);) {
    double x = 0, y = 0, z = 0;
    int a = 0, b = 0, c = 0;
    int n = 0;
    if (std::sscanf(line.c_str(), "v %lf %lf %lf", &x, &y, &z) == 3)
      n = std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", x + 0.5, y, z);
    else if (std::sscanf(line.c_str(), "f %d %d %d", &a, &b, &c) == 3)
      n = std::snprintf(buf, sizeof buf, "f %d %d %d\n", a + nv, b + nv, c + nv);
    if (n > 0) mesh.append(buf, static_cast<size_t>(n));
  }
  auto j = job(mesh);
  j.options.optimize_iterations = 1;
  client::RemeshClient c(client_options());
  const auto r = c.submit(j);
  const auto local = pipeline::run_pipeline(io::decode_mesh(mesh, io::MeshFormat::obj), j.options);
  ASSERT_FALSE(r.history.empty());
  EXPECT_EQ(r.history.front().vertices, 2 * nv);
  ASSERT_TRUE(r.history.front().self_intersections.has_value());
  ASSERT_TRUE(r.summary.self_intersections.has_value());
  EXPECT_GT(*r.history.front().self_intersections, 0);
  EXPECT_GT(*r.summary.self_intersections, 0);
  EXPECT_EQ(r.history.front().self_intersections, local.history.front().self_intersections);
  EXPECT_EQ(r.summary.self_intersections, local.summary.self_intersections);
  for (size_t i = 1; i < r.history.size(); ++i)
    EXPECT_FALSE(r.history[i].self_intersections.has_value()) << r.history[i].stage;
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
  // docs/ARCHITECTURE.md §6: meshes of hundreds of MB must pass. An icosphere of 163,842 vertices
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

TEST_F(ServiceTest, DegreeZeroIsRefusedNotTakenAsTheDefault) {
  // degree is proto3 optional: unset is the default (2), an explicit 0 is out of range.
  start();
  auto j = job(sphere_obj(1));
  j.options.degree = 0;
  client::RemeshClient c(client_options());
  try {
    c.submit(j);
    FAIL() << "degree 0 was accepted";
  } catch (const client::RemeshError& e) {
    EXPECT_EQ(e.code_name, "INVALID_ARGUMENT");
    EXPECT_NE(e.message.find("degree: 0 is out of range (1..6)"), std::string::npos) << e.what();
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

TEST_F(ServiceTest, MaxVerticesIsEnforcedWhereverTheChunksCutTheLines) {
  // The declared vertex count is scanned chunk by chunk as the upload arrives; 7-byte chunks
  // cut `v` statements everywhere, and the count is still the decoder's.
  server::ServiceOptions so;
  so.max_vertices = 161;
  start(so);
  auto o = client_options();
  o.chunk_bytes = 7;
  const auto e = submit_error(job(sphere_obj(2)), o);  // 162 vertices
  EXPECT_EQ(e.code_name, "RESOURCE_EXHAUSTED") << e.what();
  EXPECT_NE(e.message.find("max_vertices"), std::string::npos) << e.message;
  server_->shutdown(100ms, 100ms);
  so.max_vertices = 162;
  start(so);
  o = client_options();
  o.chunk_bytes = 7;
  EXPECT_EQ(client::RemeshClient(o).submit(job(sphere_obj(2))).history.front().vertices, 162);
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

TEST_F(ServiceTest, ServerInfoListsCoreFormatsAndStages) {
  // The lists come from core, not from a copy in the server: what io decodes and encodes (and
  // refine's curved-mesh formats, in a build with their writers), and the pipeline's stages.
  start();
  const auto info = client::RemeshClient(client_options()).info();
  std::vector<std::string> in, out;
  for (const auto f : io::readable_formats()) in.emplace_back(io::format_name(f));
  for (const auto f : io::writable_formats()) out.emplace_back(io::format_name(f));
  if (server::have_refined_writers())
    out.insert(out.end(), refine::refined_format_names().begin(),
               refine::refined_format_names().end());
  EXPECT_EQ(info.input_formats, in);
  EXPECT_EQ(info.output_formats, out);
  EXPECT_EQ(info.stages, pipeline::stage_names());
  EXPECT_EQ(in, (std::vector<std::string>{"obj", "draco", "ply", "off", "stl", "glb"}));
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

}  // namespace
}  // namespace remesh::service_test

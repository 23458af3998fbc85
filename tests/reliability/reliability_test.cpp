// Reliability tests against the real remesh-server binary (a child process on 127.0.0.1, port 0
// + --port-file; tests/support/server_process.h):
//  - every hostile input and bad job spec goes through the server and ends with a typed status
//    (INVALID_ARGUMENT / FAILED_PRECONDITION / RESOURCE_EXHAUSTED for limits) whose message names
//    what and where; after each, and after all of them on one server, a valid job succeeds;
//  - auth (--auth-token-file): a missing or wrong token is UNAUTHENTICATED and no job runs;
//    TLS: plaintext clients and clients with another CA are refused.
// The faults (clients and the server killed, clients that stop reading) are in
// reliability_faults_test.cpp. RELIABILITY_VERBOSE=1 prints each hostile case's status and
// message. Jobs are sent with the raw gRPC API where the client library cannot express the
// input (unknown enum values, protocol errors, lies about sizes) and with the client library
// otherwise.
#include <algorithm>

#include "tests/reliability/reliability_support.h"
#include "tests/support/draco_bomb.h"

namespace remesh::reliability {
namespace {

// ---- hostile inputs --------------------------------------------------------------------------

std::string random_bytes(size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::string s(n, '\0');
  for (auto& c : s) c = static_cast<char>(rng() & 0xFF);
  return s;
}

using test_support::draco_face_bomb;

std::string truncated_obj() {
  // Cut inside the 100th line (a vertex line): "v 0.52" has one coordinate.
  const std::string s = sphere_obj(2);
  size_t pos = 0;
  for (int line = 1; line < 100; ++line) pos = s.find('\n', pos) + 1;
  return s.substr(0, pos + 6);
}

std::string nan_stl() {
  std::string s = io::encode_mesh(shapes::icosphere(1), io::MeshFormat::stl, {.binary = true});
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(s.data() + 84 + 50 * 5 + 12, &nan, 4);  // triangle 5, first corner x
  return s;
}

std::string nan_ply() {
  TriMesh m = shapes::icosphere(0);
  m.point(VertexHandle(3)) = Vec3(0.25, 0.25, 0.25);  // a float that appears once
  std::string s = io::encode_mesh(m, io::MeshFormat::ply, {.binary = true});
  const float quarter = 0.25f, nan = std::numeric_limits<float>::quiet_NaN();
  for (size_t i = s.find("end_header"); i + 4 <= s.size(); ++i)
    if (std::memcmp(s.data() + i, &quarter, 4) == 0) {
      std::memcpy(s.data() + i, &nan, 4);
      break;
    }
  return s;
}

std::string million_corner_face() {
  // Three vertices and one face statement with a million corners (~7 MB).
  std::string s = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf";
  s.reserve(8'000'000);
  for (int i = 1; i <= 1'000'000; ++i) s.append(1, ' ').append(std::to_string(i));
  return s + "\n";
}

std::string stl_count_bomb(uint32_t claimed) {
  std::string s(80, ' ');
  s.replace(0, 6, "binary");
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  s.append(50, '\0');
  return s;
}

const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

struct HostileCase {
  std::string name;
  std::function<std::vector<v1::RemeshRequest>()> messages;
  std::vector<Code> codes;          ///< any of these
  std::vector<std::string> names;   ///< every one must be in the message
};

/// A mesh input case: the bytes in `format`, a plain spec.
HostileCase mesh_case(std::string name, v1::MeshFormat f, std::function<std::string()> bytes,
                      std::vector<Code> codes, std::vector<std::string> names) {
  return {std::move(name), [f, bytes] { return job_messages(spec_of(f), bytes()); },
          std::move(codes), std::move(names)};
}

/// A topology case: refused with --repair off (REPAIR_MODE_OFF); the default repairs it.
HostileCase repair_off_case(std::string name, std::function<std::string()> bytes,
                            std::vector<std::string> names) {
  return {std::move(name),
          [bytes] {
            v1::JobSpec s = spec_of(v1::MESH_FORMAT_OBJ);
            s.mutable_options()->set_repair(v1::REPAIR_MODE_OFF);
            return job_messages(s, bytes());
          },
          {Code::FAILED_PRECONDITION}, std::move(names)};
}

/// A job-spec case: a valid small OBJ mesh with a spec changed by `edit`.
HostileCase spec_case(std::string name, std::function<void(v1::JobSpec&)> edit,
                      std::vector<std::string> names, std::vector<Code> codes = {Code::INVALID_ARGUMENT}) {
  return {std::move(name),
          [edit] {
            v1::JobSpec s = spec_of(v1::MESH_FORMAT_OBJ);
            edit(s);
            return job_messages(s, sphere_obj(1));
          },
          std::move(codes), std::move(names)};
}

constexpr auto kObj = v1::MESH_FORMAT_OBJ;
constexpr auto kDraco = v1::MESH_FORMAT_DRACO;
constexpr auto kPly = v1::MESH_FORMAT_PLY;
constexpr auto kOff = v1::MESH_FORMAT_OFF;
constexpr auto kStl = v1::MESH_FORMAT_STL;
const std::vector<Code> kInvalid{Code::INVALID_ARGUMENT};
const std::vector<Code> kTopology{Code::FAILED_PRECONDITION};
const std::vector<Code> kLimit{Code::RESOURCE_EXHAUSTED};
// Random bytes: the decoder decides which typed error; never INTERNAL/UNKNOWN.
const std::vector<Code> kTyped{Code::INVALID_ARGUMENT, Code::FAILED_PRECONDITION,
                               Code::RESOURCE_EXHAUSTED};

/// Flags of the server the hostile cases run against (limits that the bombs hit).
const std::vector<std::string> kHostileServerFlags{
    "--workers", "2", "--max-vertices", "50000", "--max-mesh-bytes", "16000000",
    "--max-iterations", "200", "--job-time-limit", std::to_string(20 * kSlow)};

const std::vector<HostileCase>& hostile_cases() {
  static const std::vector<HostileCase> cases = [] {
    std::vector<HostileCase> c;
    // -- bytes: empty, truncated, random, wrong format
    c.push_back(mesh_case("EmptyUpload", kObj, [] { return std::string(); }, kInvalid,
                          {"total_bytes", "> 0"}));
    c.push_back({"DeclaredBytesNeverSent",
                 [] { return job_messages(spec_of(kObj), "", uint64_t{1000}); }, kInvalid,
                 {"received 0 bytes", "total_bytes is 1000"}});
    c.push_back(mesh_case("TruncatedObj", kObj, truncated_obj, kInvalid, {"OBJ line 100"}));
    c.push_back(mesh_case("TruncatedDraco", kDraco, [] {
      const auto d = io::encode_mesh(shapes::icosphere(2), io::MeshFormat::draco);
      return d.substr(0, d.size() / 2);
    }, kInvalid, {"Draco"}));
    c.push_back(mesh_case("TruncatedBinaryPly", kPly, [] {
      const auto d = io::encode_mesh(shapes::icosphere(2), io::MeshFormat::ply, {.binary = true});
      return d.substr(0, d.size() * 2 / 3);
    }, kInvalid, {"PLY"}));
    c.push_back(mesh_case("TruncatedBinaryStl", kStl, [] {
      const auto d = io::encode_mesh(shapes::icosphere(2), io::MeshFormat::stl, {.binary = true});
      return d.substr(0, d.size() - 13);
    }, kInvalid, {"STL"}));
    c.push_back(mesh_case("RandomBytesObj", kObj, [] { return random_bytes(4096, 1); }, kTyped, {"OBJ"}));
    c.push_back(mesh_case("RandomBytesDraco", kDraco, [] { return random_bytes(4096, 2); }, kTyped, {"Draco"}));
    c.push_back(mesh_case("RandomBytesPly", kPly, [] { return random_bytes(4096, 3); }, kTyped, {"PLY"}));
    c.push_back(mesh_case("RandomBytesOff", kOff, [] { return random_bytes(4096, 4); }, kTyped, {"OFF"}));
    c.push_back(mesh_case("RandomBytesStl", kStl, [] { return random_bytes(4096, 5); }, kTyped, {"STL"}));
    c.push_back(mesh_case("ObjBytesDeclaredDraco", kDraco, [] { return sphere_obj(1); }, kInvalid, {"Draco"}));
    // -- NaN / Inf coordinates
    c.push_back(mesh_case("NanCoordinateObj", kObj, [] { return "v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n"; },
                          kInvalid, {"OBJ line 3"}));
    c.push_back(mesh_case("InfCoordinateObj", kObj, [] { return "v 0 0 0\nv 1 0 0\nv 0 0 -inf\nf 1 2 3\n"; },
                          kInvalid, {"OBJ line 3"}));
    c.push_back(mesh_case("NanCoordinateBinaryStl", kStl, nan_stl, kInvalid, {"STL", "triangle 5", "non-finite"}));
    c.push_back(mesh_case("NanCoordinateBinaryPly", kPly, nan_ply, kInvalid, {"PLY", "vertex 3"}));
    // -- bombs: small inputs that claim huge meshes; limits hit before allocation
    c.push_back(mesh_case("DracoBombClaims100MFaces", kDraco, [] { return draco_face_bomb(100'000'000); },
                          kLimit, {"Draco", "100000000 faces"}));
    c.push_back(mesh_case("ObjVertexStatementsOverMaxVertices", kObj, [] {
      std::string s;
      for (int i = 0; i < 100'000; ++i) s += "v\n";
      return s;
    }, kLimit, {"OBJ", "max_vertices"}));
    c.push_back(mesh_case("OffHeaderClaims20MFaces", kOff,
                          [] { return "OFF\n3 20000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n"; },
                          kTyped, {"OFF", "20000000"}));
    c.push_back(mesh_case("PlyHeaderClaims1GVertices", kPly, [] {
      return std::string("ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\n"
                         "property float x\nproperty float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n");
    }, kTyped, {"PLY", "1000000000"}));
    c.push_back(mesh_case("StlHeaderClaims20MTriangles", kStl, [] { return stl_count_bomb(20'000'000); },
                          kTyped, {"STL", "20000000"}));
    c.push_back(mesh_case("ObjFaceWithAMillionCorners", kObj, million_corner_face, kTyped, {"OBJ line 4"}));
    // -- indices near 2^31 and 2^63
    for (const char* idx : {"2147483647", "2147483648", "4294967297", "9223372036854775807",
                            "9223372036854775808", "-2147483649"}) {
      c.push_back(mesh_case(std::string("ObjIndex") + (idx[0] == '-' ? "Minus" : "") +
                                (idx[0] == '-' ? idx + 1 : idx),
                            kObj, [idx] { return kTri + "f 1 2 " + idx + "\n"; }, kInvalid,
                            {"OBJ line 4"}));
    }
    // -- topology
    c.push_back(repair_off_case("NonManifoldEdge", [] {
      return "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n";
    }, {"OBJ line 8"}));
    c.push_back(repair_off_case("NonManifoldVertex", [] {
      return "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n";
    }, {"vertex 0"}));
    c.push_back(repair_off_case("InconsistentOrientation",
                          [] { return "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nf 1 2 3\nf 1 2 4\n"; },
                          {"OBJ line 6"}));
    c.push_back(repair_off_case("DuplicateFace", [] { return kTri + "f 1 2 3\nf 1 2 3\n"; },
                          {"OBJ line 5"}));
    c.push_back(mesh_case("DegenerateFace", kObj, [] { return kTri + "f 1 2 2\n"; }, kInvalid,
                          {"OBJ line 4", "degenerate"}));
    c.push_back(mesh_case("NoFaces", kObj, [] { return kTri; }, kInvalid, {"faces"}));
    // -- job specs
    c.push_back(spec_case("DegreeNine", [](auto& s) { s.mutable_options()->set_degree(9); }, {"degree", "9"}));
    c.push_back(spec_case("DegreeNegative", [](auto& s) { s.mutable_options()->set_degree(-3); }, {"degree", "-3"}));
    c.push_back(spec_case("NegativeIterations",
                          [](auto& s) { s.mutable_options()->set_optimize_iterations(-5); }, {"optimize", "-5"}));
    c.push_back(spec_case("IterationsOverTheServerLimit",
                          [](auto& s) { s.mutable_options()->set_optimize_iterations(2'000'000'000); },
                          {"optimize", "limit of 200"}));
    c.push_back(spec_case("UnknownProjection",
                          [](auto& s) { s.mutable_options()->set_projection(static_cast<v1::Projection>(99)); },
                          {"projection", "99"}));
    c.push_back(spec_case("UnknownRefineOrder",
                          [](auto& s) { s.mutable_options()->set_refine(static_cast<v1::RefineOrder>(42)); },
                          {"refine", "42"}));
    c.push_back(spec_case("UnknownInputFormat",
                          [](auto& s) { s.set_input_format(static_cast<v1::MeshFormat>(99)); },
                          {"input_format", "unknown enum value 99"}));
    c.push_back(spec_case("UnspecifiedInputFormat",
                          [](auto& s) { s.set_input_format(v1::MESH_FORMAT_UNSPECIFIED); }, {"input_format"}));
    c.push_back(spec_case("UnknownOutputFormat",
                          [](auto& s) { s.set_output_format(static_cast<v1::MeshFormat>(77)); },
                          {"output_format", "77"}));
    c.push_back(spec_case("RefinedOutputWithoutRefine",
                          [](auto& s) { s.set_output_format(v1::MESH_FORMAT_GMSH); }, {"output_format", "refine"}));
    c.push_back(spec_case("NegativeTargetEdge", [](auto& s) {
      s.mutable_options()->set_adapt(true);
      s.mutable_options()->set_target_edge(-1);
    }, {"target_edge"}));
    c.push_back(spec_case("NanTargetEdge", [](auto& s) {
      s.mutable_options()->set_adapt(true);
      s.mutable_options()->set_target_edge(std::nan(""));
    }, {"target_edge"}));
    c.push_back(spec_case("InfiniteTargetEdge", [](auto& s) {
      s.mutable_options()->set_adapt(true);
      s.mutable_options()->set_target_edge(std::numeric_limits<double>::infinity());
    }, {"target_edge"}));
    c.push_back(spec_case("HugeRelativeTargetEdge", [](auto& s) {
      s.mutable_options()->set_adapt(true);
      s.mutable_options()->set_target_edge_rel(1e9);
    }, {"target_edge_rel", "0.001..1000"}));
    c.push_back(spec_case("BothTargetEdges", [](auto& s) {
      s.mutable_options()->set_adapt(true);
      s.mutable_options()->set_target_edge(0.1);
      s.mutable_options()->set_target_edge_rel(1);
    }, {"target_edge", "target_edge_rel"}));
    c.push_back(spec_case("AbsurdlySmallTargetEdge", [](auto& s) {
      s.mutable_options()->set_adapt(true);
      s.mutable_options()->set_target_edge(1e-9);
    }, {"target_edge: 1e-09", "limit 5e7"}, {Code::INVALID_ARGUMENT, Code::RESOURCE_EXHAUSTED}));
    c.push_back(spec_case("AdaptWithoutTarget", [](auto& s) { s.mutable_options()->set_adapt(true); },
                          {"adapt", "target_edge"}));
    c.push_back(spec_case("DracoBitsOutOfRange", [](auto& s) { s.set_draco_quantization_bits(31); },
                          {"draco_quantization_bits", "31"}));
    c.push_back(spec_case("NegativeTimeLimit", [](auto& s) { s.set_time_limit_s(-1); }, {"time_limit_s"}));
    c.push_back(spec_case("NanTimeLimit", [](auto& s) { s.set_time_limit_s(std::nan("")); }, {"time_limit_s"}));
    c.push_back(spec_case("AbsurdEvolveStep", [](auto& s) {
      s.mutable_options()->set_evolve_time(1e300);
      s.mutable_options()->set_evolve_dt(1e-300);
    }, {"max_iterations", "t = 1e+300", "dt = 1e-300"}, {Code::INVALID_ARGUMENT, Code::RESOURCE_EXHAUSTED}));
    c.push_back(spec_case("NegativeAdaptEvery",
                          [](auto& s) { s.mutable_options()->set_adapt_every(-2); }, {"adapt_every"}));
    c.push_back(spec_case("BadReferenceSpec",
                          [](auto& s) { s.mutable_options()->set_reference("sphere:r=-1"); }, {"sphere"}));
    // -- protocol
    c.push_back({"ChunkBeforeSpec", [] { return std::vector{chunk_message("v 0 0 0\n")}; }, kInvalid,
                 {"first message must be a JobSpec"}});
    c.push_back({"SpecSentTwice", [] {
      const auto s = spec_message([] { auto s = spec_of(kObj); s.set_total_bytes(10); return s; }());
      return std::vector{s, s};
    }, kInvalid, {"JobSpec sent twice"}});
    c.push_back({"MoreBytesThanDeclared",
                 [] { return job_messages(spec_of(kObj), sphere_obj(1), uint64_t{100}); }, kInvalid,
                 {"more bytes than JobSpec.total_bytes (100)"}});
    c.push_back({"EmptyRequest", [] { return std::vector{v1::RemeshRequest()}; }, kInvalid,
                 {"empty RemeshRequest"}});
    c.push_back({"HalfCloseWithoutSpec", [] { return std::vector<v1::RemeshRequest>{}; }, kInvalid,
                 {"closed before a JobSpec"}});
    c.push_back({"UploadOverMaxMeshBytes",
                 [] { return job_messages(spec_of(kObj), "", uint64_t{1} << 40); }, kLimit,
                 {"total_bytes", "limit of 16000000 bytes"}});
    return c;
  }();
  return cases;
}

void expect_typed_refusal(const HostileCase& c, const RawOutcome& r) {
  if (std::getenv("RELIABILITY_VERBOSE")) std::cerr << c.name << " -> " << r.describe() << "\n";
  EXPECT_THAT(c.codes, ::testing::Contains(r.code)) << c.name << " -> " << r.describe();
  for (const auto& n : c.names) EXPECT_THAT(r.message, HasSubstr(n)) << c.name;
  EXPECT_TRUE(r.result.empty()) << c.name;
}

class HostileThroughServer : public ::testing::TestWithParam<size_t> {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir("remesh-hostile");
    server_ = new ServerProcess(server_bin(), kHostileServerFlags, dir_->path());
    server_->start();
  }
  static void TearDownTestSuite() {
    delete server_;
    delete dir_;
    server_ = nullptr;
    dir_ = nullptr;
  }
  static TempDir* dir_;
  static ServerProcess* server_;
};
TempDir* HostileThroughServer::dir_ = nullptr;
ServerProcess* HostileThroughServer::server_ = nullptr;

TEST_P(HostileThroughServer, RefusedNamingWhatAndWhereThenServerStillServes) {
  const HostileCase& c = hostile_cases()[GetParam()];
  const auto t0 = Clock::now();
  const RawOutcome r = raw_stream(server_->address(), c.messages());
  expect_typed_refusal(c, r);
  EXPECT_LT(Clock::now() - t0, kSlow * 10s) << c.name;
  expect_server_still_serving(*server_);
}

INSTANTIATE_TEST_SUITE_P(Inputs, HostileThroughServer,
                         ::testing::Range(size_t{0}, hostile_cases().size()),
                         [](const ::testing::TestParamInfo<size_t>& i) {
                           return hostile_cases()[i.param].name;
                         });

// All of them on one server, one after the other, then valid jobs; every job has a log line
// with its status, and the server's memory did not explode (the bombs were refused before
// allocating).
TEST(HostileServer, AllHostileInputsOnOneServerThenValidJobsSucceed) {
  TempDir dir("remesh-hostile-all");
  ServerProcess server(server_bin(), kHostileServerFlags, dir.path());
  server.start();
  expect_server_still_serving(server);
  const long rss0 = server.rss_kb();
  long peak = rss0;
  std::vector<std::string> statuses;
  for (const auto& c : hostile_cases()) {
    const RawOutcome r = raw_stream(server.address(), c.messages());
    expect_typed_refusal(c, r);
    statuses.push_back(code_name(r.code));
    peak = std::max(peak, server.rss_kb());
    ASSERT_TRUE(server.running()) << "after " << c.name << ":\n" << server.log();
  }
  expect_server_still_serving(server);
  ASSERT_TRUE(server.wait_job_lines(statuses.size() + 4)) << server.log();
  // A job's line is written when it ends, which can be after its client has its answer and
  // has sent the next job (a refusal at upload ends sooner than one by a worker): the lines
  // are put in the order of the jobs' ids, which the server gives in order of arrival.
  auto lines = server.job_lines();
  std::ranges::sort(lines, {}, [](const std::string& l) { return json_field(l, "id"); });
  for (size_t i = 0; i < statuses.size(); ++i)
    EXPECT_EQ(json_field(lines[2 + i], "status"), statuses[i]) << lines[2 + i];
  for (size_t i = lines.size() - 2; i < lines.size(); ++i)
    EXPECT_EQ(json_field(lines[i], "status"), "OK") << lines[i];
  // The largest input (7 MB) is buffered once; 100M-face claims would be gigabytes.
  if (!test_support::kSanitized) {
    EXPECT_LT(peak - rss0, 200 * 1024) << "server RSS grew from " << rss0 << " to " << peak << " KiB";
  }
  if (HasFailure())  // each job's queue, run and total seconds, to tell a slow stage from a stall
    for (const auto& l : lines) std::cerr << l << "\n";
  RecordProperty("rss_kb_before", static_cast<int>(rss0));
  RecordProperty("rss_kb_peak", static_cast<int>(peak));
}

TEST(HostileServer, DuplicateVerticesAreWeldedOrKeptWithRepairOff) {
  // Every vertex twice: two coincident copies of a sphere, each copy using its own vertices.
  TempDir dir("remesh-dup");
  ServerProcess server(server_bin(), {"--workers", "1"}, dir.path());
  server.start();
  const TriMesh sphere = shapes::icosphere(1);
  std::ostringstream obj;
  obj.precision(17);
  for (int copy = 0; copy < 2; ++copy)
    for (auto v : sphere.vertices())
      obj << "v " << sphere.point(v).x() << " " << sphere.point(v).y() << " " << sphere.point(v).z() << "\n";
  for (int copy = 0; copy < 2; ++copy)
    for (auto f : sphere.faces()) {
      obj << "f";
      for (auto v : sphere.fv_range(f)) obj << " " << v.idx() + 1 + copy * 42;
      obj << "\n";
    }
  client::RemeshClient c(client_options(server.address()));
  // Repair on (the default): the copies weld into one sphere; the second copy's faces are
  // then exact duplicates and go. Every action is a warning.
  const auto r = c.submit(obj_job(obj.str()));
  EXPECT_EQ(r.history.front().vertices, 42);
  EXPECT_EQ(r.history.front().repaired, 42 + 80);
  EXPECT_EQ(io::decode_mesh(r.result, io::MeshFormat::obj).n_faces(), 80u);
  EXPECT_THAT(r.warnings, ::testing::Contains(::testing::HasSubstr("42 coincident vertices welded")));
  EXPECT_THAT(r.warnings, ::testing::Contains(::testing::HasSubstr("80 duplicated faces removed")));
  // Repair off: accepted and kept as given.
  auto job = obj_job(obj.str());
  job.options.repair = false;
  const auto kept = c.submit(job);
  EXPECT_EQ(kept.history.front().vertices, 84);
  EXPECT_EQ(kept.history.front().repaired, 0);
  EXPECT_EQ(io::decode_mesh(kept.result, io::MeshFormat::obj).n_faces(), 160u);
}

// Coordinates at 1e-9 and 1e9: the same job through the server gives the same angles, and the
// result is the scaled result of the unit-size job.
TEST(HostileServer, ScaleInvariantResultsAt1eMinus9And1e9) {
  TempDir dir("remesh-scale");
  ServerProcess server(server_bin(), {"--workers", "2"}, dir.path());
  server.start();
  client::RemeshClient c(client_options(server.address()));
  auto run = [&](double s) {
    auto j = obj_job(sphere_obj(2, s));
    j.options.optimize_iterations = 2;
    return c.submit(j);
  };
  const auto ref = run(1.0);
  const TriMesh ref_mesh = io::decode_mesh(ref.result, io::MeshFormat::obj);
  for (double s : {1e-9, 1e9}) {
    const auto r = run(s);
    EXPECT_NEAR(r.summary.min_angle_deg, ref.summary.min_angle_deg, 1e-6 * ref.summary.min_angle_deg) << s;
    EXPECT_NEAR(r.summary.max_angle_deg, ref.summary.max_angle_deg, 1e-6 * ref.summary.max_angle_deg) << s;
    ASSERT_EQ(r.history.size(), ref.history.size());
    EXPECT_EQ(r.summary.folded, ref.summary.folded);
    const TriMesh m = io::decode_mesh(r.result, io::MeshFormat::obj);
    ASSERT_EQ(m.n_vertices(), ref_mesh.n_vertices());
    double worst = 0;
    for (auto v : m.vertices())
      worst = std::max(worst, (m.point(v) / s - ref_mesh.point(v)).norm());
    EXPECT_LT(worst, 1e-6) << "scale " << s << ": result / scale differs from the unit result";
  }
}

// ---- auth and TLS ----------------------------------------------------------------------------

class AuthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    test_support::write_file(dir_ / "token", "tok-123\n");
    server_ = std::make_unique<ServerProcess>(
        server_bin(), std::vector<std::string>{"--workers", "1", "--auth-token-file", (dir_ / "token").string()},
        dir_.path());
    server_->start();
  }
  TempDir dir_{"remesh-auth"};
  std::unique_ptr<ServerProcess> server_;
};

TEST_F(AuthTest, MissingOrWrongTokenIsUnauthenticatedAndNoJobRuns) {
  const std::string mesh = sphere_obj(4);  // ~150 KB: the upload is refused, not read
  const auto msgs = job_messages(spec_of(kObj), mesh);
  const std::vector<std::string> bad_tokens{"", "Bearer tok-12", "Bearer tok-1234", "Bearer TOK-123",
                                            "tok-123", "Bearer  tok-123", "Basic tok-123"};
  for (const auto& t : bad_tokens) {
    const auto t0 = Clock::now();
    const RawOutcome r = raw_stream(server_->address(), msgs, t);
    EXPECT_EQ(r.code, Code::UNAUTHENTICATED) << "'" << t << "': " << r.describe();
    EXPECT_THAT(r.message, HasSubstr("bearer token"));
    EXPECT_FALSE(r.accepted);
    EXPECT_EQ(r.metrics, 0);
    EXPECT_LT(Clock::now() - t0, kSlow * 5s);
  }
  // The client library and the CLI without a token, and with a wrong one.
  auto o = client_options(server_->address());
  try {
    client::RemeshClient(o).submit(obj_job(mesh));
    ADD_FAILURE() << "submitted without a token";
  } catch (const client::RemeshError& e) {
    EXPECT_EQ(e.code_name, "UNAUTHENTICATED");
  }
  o.auth_token = "nope";
  EXPECT_THROW(client::RemeshClient(o).info(), client::RemeshError);
  test_support::write_file(dir_ / "in.obj", mesh);
  test_support::write_file(dir_ / "wrong", "tok-12\n");
  Process cli({client_bin(), "submit", (dir_ / "in.obj").string(), (dir_ / "out.obj").string(),
               "--server", server_->address(), "--retries", "3", "--quiet", "--auth-token-file",
               (dir_ / "wrong").string()},
              {}, dir_ / "cli.err");
  EXPECT_EQ(cli.exit_code(20s), 1);
  EXPECT_THAT(test_support::slurp(dir_ / "cli.err"), HasSubstr("UNAUTHENTICATED"));
  EXPECT_FALSE(std::filesystem::exists(dir_ / "out.obj"));

  // No job ran: every logged stream ended UNAUTHENTICATED before its spec was read (no bytes,
  // no decode, never queued or run), and nothing is running or queued.
  const size_t refused = bad_tokens.size() + 2;
  ASSERT_TRUE(server_->wait_job_lines(refused)) << server_->log();
  const auto lines = server_->job_lines();
  EXPECT_EQ(lines.size(), refused);
  for (const auto& l : lines) {
    EXPECT_EQ(json_field(l, "status"), "UNAUTHENTICATED") << l;
    EXPECT_EQ(json_field(l, "input_bytes"), "0") << l;
    EXPECT_EQ(json_field(l, "vertices_in"), "0") << l;
    EXPECT_EQ(l.find("\"queue_s\""), std::string::npos) << l;
    EXPECT_EQ(l.find("\"run_s\""), std::string::npos) << l;
  }
  o.auth_token = "tok-123";
  const auto info = client::RemeshClient(o).info();
  EXPECT_TRUE(info.auth_required);
  EXPECT_EQ(info.running_jobs, 0);
  EXPECT_EQ(info.queue_depth, 0);
}

TEST_F(AuthTest, RightTokenRunsTheJobAndHealthNeedsNoToken) {
  auto o = client_options(server_->address());
  EXPECT_EQ(client::RemeshClient(o).health(), "SERVING");
  const RawOutcome r = raw_stream(server_->address(), job_messages(spec_of(kObj), sphere_obj(1)),
                                  "Bearer tok-123");
  EXPECT_EQ(r.code, Code::OK) << r.describe();
  EXPECT_EQ(io::decode_mesh(r.result, io::MeshFormat::obj).n_vertices(), 42u);
  // The CLI reads the token file (trailing newline trimmed).
  test_support::write_file(dir_ / "in.obj", sphere_obj(1));
  Process cli({client_bin(), "submit", (dir_ / "in.obj").string(), (dir_ / "out.obj").string(),
               "--server", server_->address(), "--quiet", "--auth-token-file", (dir_ / "token").string()},
              {}, dir_ / "cli.err");
  EXPECT_EQ(cli.exit_code(20s), 0) << test_support::slurp(dir_ / "cli.err");
  EXPECT_TRUE(server_->wait_job_lines(2));
  for (const auto& l : server_->job_lines()) EXPECT_EQ(json_field(l, "status"), "OK") << l;
}

/// A self-signed certificate for localhost/127.0.0.1 in `dir` (cert.pem, key.pem); false
/// when openssl is missing.
bool make_cert(const std::filesystem::path& dir, const std::string& name) {
  const std::string cmd =
      "openssl req -x509 -newkey rsa:2048 -nodes -days 1 -subj /CN=localhost "
      "-addext subjectAltName=DNS:localhost,IP:127.0.0.1 -keyout " + (dir / (name + "-key.pem")).string() +
      " -out " + (dir / (name + "-cert.pem")).string() + " >/dev/null 2>&1";
  return std::system(cmd.c_str()) == 0;
}

// service_test covers TLS + token in-process (plaintext fails, no token is UNAUTHENTICATED);
// here: the binary's --tls-cert/--tls-key, the status codes, other CAs, the CLI, and that a
// refused client never reaches the service (no job line).
TEST(TlsServer, PlaintextAndUntrustedClientsAreRefusedBeforeTheService) {
  TempDir dir("remesh-tls");
  if (!make_cert(dir.path(), "server") || !make_cert(dir.path(), "other"))
    GTEST_SKIP() << "openssl is not available";
  test_support::write_file(dir / "token", "tls-tok");
  ServerProcess server(server_bin(),
                       {"--workers", "1", "--tls-cert", (dir / "server-cert.pem").string(), "--tls-key",
                        (dir / "server-key.pem").string(), "--auth-token-file", (dir / "token").string()},
                       dir.path());
  server.start();
  const std::string mesh = sphere_obj(1);
  const auto msgs = job_messages(spec_of(kObj), mesh);

  // Plaintext: the handshake fails; UNAVAILABLE, for jobs, info and health alike.
  EXPECT_EQ(raw_stream(server.address(), msgs, "Bearer tls-tok").code, Code::UNAVAILABLE);
  auto plain = client_options(server.address());
  plain.auth_token = "tls-tok";
  try {
    client::RemeshClient(plain).info();
    ADD_FAILURE() << "plaintext info succeeded";
  } catch (const client::RemeshError& e) {
    EXPECT_EQ(e.code_name, "UNAVAILABLE") << e.what();
  }
  EXPECT_THROW(client::RemeshClient(plain).health(), client::RemeshError);

  // TLS with another CA: the server's certificate is not trusted.
  grpc::SslCredentialsOptions other;
  other.pem_root_certs = test_support::slurp(dir / "other-cert.pem");
  EXPECT_EQ(raw_stream(server.address(), msgs, "Bearer tls-tok", grpc::SslCredentials(other)).code,
            Code::UNAVAILABLE);

  // The CLI without --tls-ca, then with it.
  test_support::write_file(dir / "in.obj", mesh);
  std::vector<std::string> cli_args{client_bin(), "submit", (dir / "in.obj").string(),
                                    (dir / "out.obj").string(), "--server", server.address(),
                                    "--quiet", "--retries", "0", "--auth-token-file",
                                    (dir / "token").string()};
  {
    Process cli(cli_args, {}, dir / "cli-plain.err");
    EXPECT_EQ(cli.exit_code(20s), 1);
    EXPECT_THAT(test_support::slurp(dir / "cli-plain.err"), HasSubstr("UNAVAILABLE"));
  }
  EXPECT_TRUE(server.job_lines().empty()) << "a refused connection reached the service:\n"
                                          << server.log();

  // Trusted TLS without the token: UNAUTHENTICATED; with it: OK (library and CLI).
  grpc::SslCredentialsOptions trusted;
  trusted.pem_root_certs = test_support::slurp(dir / "server-cert.pem");
  EXPECT_EQ(raw_stream(server.address(), msgs, "", grpc::SslCredentials(trusted)).code,
            Code::UNAUTHENTICATED);
  const RawOutcome ok = raw_stream(server.address(), msgs, "Bearer tls-tok", grpc::SslCredentials(trusted));
  EXPECT_EQ(ok.code, Code::OK) << ok.describe();
  cli_args.insert(cli_args.end(), {"--tls-ca", (dir / "server-cert.pem").string()});
  Process cli(cli_args, {}, dir / "cli-tls.err");
  EXPECT_EQ(cli.exit_code(20s), 0) << test_support::slurp(dir / "cli-tls.err");
  EXPECT_EQ(io::decode_mesh(test_support::slurp(dir / "out.obj"), io::MeshFormat::obj).n_vertices(), 42u);
}

}  // namespace
}  // namespace remesh::reliability

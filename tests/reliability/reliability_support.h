#pragma once
/// @file reliability_support.h
/// Shared by the reliability tests (reliability_test.cpp: hostile inputs, auth and TLS;
/// reliability_faults_test.cpp: client and server faults): raw Remesh streams, the client
/// library against a child remesh-server, and the still-serving check.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <future>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <grpcpp/grpcpp.h>
#include <gtest/gtest.h>

#include "client/remesh_client.h"
#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "remesh/v1/remesh.grpc.pb.h"
#include "tests/support/server_process.h"

namespace remesh::reliability {

using namespace std::chrono_literals;
using ::testing::HasSubstr;
using test_support::json_field;
using test_support::Process;
using test_support::ServerProcess;
using test_support::TempDir;
using test_support::wait_until;
using Code = grpc::StatusCode;
using Clock = std::chrono::steady_clock;

/// Sanitizer builds run the server several times slower: longer waits, smaller meshes.
constexpr int kSlow = test_support::kSanitized ? 4 : 1;

inline const char* code_name(Code c) {
  static const char* names[] = {"OK", "CANCELLED", "UNKNOWN", "INVALID_ARGUMENT",
                                "DEADLINE_EXCEEDED", "NOT_FOUND", "ALREADY_EXISTS",
                                "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
                                "ABORTED", "OUT_OF_RANGE", "UNIMPLEMENTED", "INTERNAL",
                                "UNAVAILABLE", "DATA_LOSS", "UNAUTHENTICATED"};
  const int i = static_cast<int>(c);
  return i >= 0 && i <= 16 ? names[i] : "?";
}

inline std::string obj_of(const TriMesh& m) { return io::encode_mesh(m, io::MeshFormat::obj); }
inline std::string sphere_obj(int level, double radius = 1.0) {
  return obj_of(shapes::icosphere(level, radius));
}

// ---- raw streams -----------------------------------------------------------------------------

struct RawOutcome {
  Code code = Code::UNKNOWN;
  std::string message;
  std::string result;
  bool accepted = false;
  int metrics = 0;
  std::string describe() const { return std::string(code_name(code)) + ": " + message; }
};

/// Sends `msgs` on one Remesh stream (stops writing at the first failed write), half-closes,
/// reads everything and returns the final status. Every call has a 30 s deadline (x kSlow).
inline RawOutcome raw_stream(const std::string& addr, const std::vector<v1::RemeshRequest>& msgs,
                      const std::string& token = {},
                      std::shared_ptr<grpc::ChannelCredentials> creds = nullptr) {
  auto channel = grpc::CreateChannel(addr, creds ? creds : grpc::InsecureChannelCredentials());
  auto stub = v1::Remesher::NewStub(channel);
  grpc::ClientContext ctx;
  ctx.set_deadline(std::chrono::system_clock::now() + kSlow * 30s);
  if (!token.empty()) ctx.AddMetadata("authorization", token);
  auto stream = stub->Remesh(&ctx);
  bool open = true;
  for (const auto& m : msgs) {
    if (!(open = stream->Write(m))) break;
  }
  if (open) stream->WritesDone();
  RawOutcome out;
  v1::RemeshEvent ev;
  while (stream->Read(&ev)) {
    if (ev.has_accepted()) out.accepted = true;
    if (ev.has_metrics()) ++out.metrics;
    if (ev.event_case() == v1::RemeshEvent::kResultChunk) out.result += ev.result_chunk();
  }
  const grpc::Status st = stream->Finish();
  out.code = st.error_code();
  out.message = st.error_message();
  return out;
}

inline v1::RemeshRequest spec_message(const v1::JobSpec& spec) {
  v1::RemeshRequest r;
  *r.mutable_spec() = spec;
  return r;
}
inline v1::RemeshRequest chunk_message(std::string bytes) {
  v1::RemeshRequest r;
  r.set_mesh_chunk(std::move(bytes));
  return r;
}

/// spec (total_bytes = the mesh size unless `declared` is given) + 256 KiB chunks.
inline std::vector<v1::RemeshRequest> job_messages(v1::JobSpec spec, const std::string& mesh,
                                            std::optional<uint64_t> declared = std::nullopt) {
  spec.set_total_bytes(declared.value_or(mesh.size()));
  std::vector<v1::RemeshRequest> r{spec_message(spec)};
  for (size_t off = 0; off < mesh.size(); off += 256 << 10)
    r.push_back(chunk_message(mesh.substr(off, 256 << 10)));
  return r;
}

inline v1::JobSpec spec_of(v1::MeshFormat in) {
  v1::JobSpec s;
  s.set_input_format(in);
  return s;
}

// ---- the client library ----------------------------------------------------------------------

inline client::ClientOptions client_options(const std::string& addr) {
  client::ClientOptions o;
  o.server = addr;
  o.timeout_s = kSlow * 30;  // sanitizer builds under load: a 1.3 MB job took up to 28 s (TSan)
  o.retries = 0;
  return o;
}

inline client::Job obj_job(std::string mesh) {
  client::Job j;
  j.mesh = std::move(mesh);
  j.input_format = "obj";
  return j;
}

/// A small valid job (OBJ, one optimize iteration) and a Draco one: both must succeed.
inline void expect_server_still_serving(ServerProcess& server) {
  ASSERT_TRUE(server.running()) << "the server process is gone:\n" << server.log();
  client::RemeshClient c(client_options(server.address()));
  EXPECT_EQ(c.health(), "SERVING");
  auto j = obj_job(sphere_obj(1));
  j.options.optimize_iterations = 1;
  const auto r = c.submit(j);
  EXPECT_EQ(io::decode_mesh(r.result, io::MeshFormat::obj).n_vertices(), 42u);
  client::Job d;
  d.mesh = io::encode_mesh(shapes::icosphere(1), io::MeshFormat::draco);
  d.input_format = "draco";
  EXPECT_EQ(io::decode_mesh(c.submit(d).result, io::MeshFormat::draco).n_faces(), 80u);
}

inline std::string server_bin() { return REMESH_SERVER_BIN; }
inline std::string client_bin() { return REMESH_CLIENT_BIN; }
inline std::string peer_bin() { return REMESH_PEER_BIN; }

}  // namespace remesh::reliability

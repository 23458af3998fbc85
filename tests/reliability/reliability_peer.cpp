// reliability_peer: a misbehaving Remesh client for the fault tests, driven by the raw gRPC API
// so that it can stop at any point of a job stream. It prints one line on stdout when it has
// reached the point (the test then kills it with SIGKILL) and waits there forever.
//
//   reliability_peer upload-stall   ADDR MESH FORMAT   spec + half of the mesh, then "UPLOADING <n>"
//   reliability_peer download-stall ADDR MESH FORMAT   whole job, reads up to the first result
//                                                      chunk, then "DOWNLOADING <n>"
//   reliability_peer no-read        ADDR MESH FORMAT   whole job and half-close, never reads,
//                                                      "SENT <n>"
//   reliability_peer hold-child     PROGRAM ARG -      starts PROGRAM ARG as a test_support::Process,
//                                                      then "CHILD <pid>" (the harness's children
//                                                      must die with it)
// FORMAT: obj or draco. Exit 1 (with a line on stderr) when the stream ends before the point.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include <grpcpp/grpcpp.h>

#include "remesh/v1/remesh.grpc.pb.h"
#include "tests/support/server_process.h"

namespace {

[[noreturn]] void wait_forever(const std::string& line) {
  std::cout << line << std::endl;
  for (;;) ::pause();
}

int fail(const std::string& what) {
  std::cerr << "reliability_peer: " << what << std::endl;
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 5) return fail("usage: MODE ADDR MESH FORMAT");
  const std::string mode = argv[1], addr = argv[2], format = argv[4];
  if (mode == "hold-child") {
    remesh::test_support::Process child({argv[2], argv[3]}, "", "");
    wait_forever("CHILD " + std::to_string(child.pid()));
  }
  std::ifstream in(argv[3], std::ios::binary);
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string mesh = buf.str();
  if (mesh.empty()) return fail("empty mesh file");

  // A slow reader's transport: no BDP-driven window growth, a 64 KiB stream window, so what
  // the server can hand to the transport beyond what the peer reads stays small.
  grpc::ChannelArguments args;
  args.SetInt(GRPC_ARG_HTTP2_BDP_PROBE, 0);
  args.SetInt(GRPC_ARG_HTTP2_STREAM_LOOKAHEAD_BYTES, 64 << 10);
  args.SetMaxReceiveMessageSize(4 << 20);
  auto channel = grpc::CreateCustomChannel(addr, grpc::InsecureChannelCredentials(), args);
  auto stub = remesh::v1::Remesher::NewStub(channel);
  grpc::ClientContext ctx;
  auto stream = stub->Remesh(&ctx);

  remesh::v1::RemeshRequest req;
  auto* spec = req.mutable_spec();
  spec->set_input_format(format == "draco" ? remesh::v1::MESH_FORMAT_DRACO
                                           : remesh::v1::MESH_FORMAT_OBJ);
  spec->set_total_bytes(mesh.size());
  spec->set_client_tag("peer-" + mode);
  if (!stream->Write(req)) return fail("spec not written");
  const size_t chunk = 64 << 10;
  const size_t upto = mode == "upload-stall" ? mesh.size() / 2 : mesh.size();
  size_t sent = 0;
  for (size_t off = 0; off < upto; off += chunk) {
    req.Clear();
    req.set_mesh_chunk(mesh.substr(off, std::min(chunk, upto - off)));
    if (!stream->Write(req)) return fail("stream closed during the upload");
    sent = off + std::min(chunk, upto - off);
  }
  if (mode == "upload-stall") wait_forever("UPLOADING " + std::to_string(sent));
  if (!stream->WritesDone()) return fail("half-close failed");
  if (mode == "no-read") wait_forever("SENT " + std::to_string(sent));
  if (mode != "download-stall") return fail("unknown mode " + mode);

  remesh::v1::RemeshEvent ev;
  size_t events = 0;
  while (stream->Read(&ev)) {
    ++events;
    if (ev.event_case() == remesh::v1::RemeshEvent::kResultChunk)
      wait_forever("DOWNLOADING " + std::to_string(events));
  }
  const grpc::Status st = stream->Finish();
  return fail("stream ended before a result chunk: " + std::to_string(st.error_code()) + " " +
              st.error_message());
}

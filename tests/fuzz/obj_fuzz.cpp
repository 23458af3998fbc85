// libFuzzer target: the OBJ reader (core/io decode_mesh, MeshFormat::obj).
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace remesh;
  if (size > fuzz::kMaxInput) return -1;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::expect_typed_errors("OBJ", [&] {
    io::DecodeReport report;
    const TriMesh mesh = io::decode_mesh(bytes, io::MeshFormat::obj, fuzz::fuzz_limits(), &report);
    fuzz::check_decoded(mesh);
    if (report.faces_read != static_cast<int64_t>(mesh.n_faces()))
      fuzz::die("OBJ", "DecodeReport::faces_read differs from the mesh");
  });
  return 0;
}

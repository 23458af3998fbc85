// libFuzzer target: the glTF reader (core/io decode_mesh, MeshFormat::glb: binary .glb and JSON
// .gltf), through tinygltf, the node hierarchy, the accessors and the Draco extension.
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace remesh;
  if (size > fuzz::kMaxInput) return -1;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fuzz::expect_typed_errors("glTF", [&] {
    const TriMesh mesh = io::decode_mesh(bytes, io::MeshFormat::glb, fuzz::fuzz_limits());
    fuzz::check_decoded(mesh);
  });
  return 0;
}

// libFuzzer target: the PLY/OFF/STL readers (OpenMesh IO + our soup checks). The first byte
// selects the format (mod 3); the rest is the file.
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace remesh;
  if (size < 1 || size > fuzz::kMaxInput) return -1;
  static constexpr io::MeshFormat kFormats[] = {io::MeshFormat::ply, io::MeshFormat::off,
                                                io::MeshFormat::stl};
  const io::MeshFormat format = kFormats[data[0] % 3];
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  fuzz::expect_typed_errors("PLY/OFF/STL", [&] {
    const TriMesh mesh = io::decode_mesh(bytes, format, fuzz::fuzz_limits());
    fuzz::check_decoded(mesh);
  });
  return 0;
}

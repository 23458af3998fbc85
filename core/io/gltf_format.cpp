// Binary glTF 2.0 (.glb) through libdraco's glTF support (tinygltf inside): one mesh, positions
// only, with KHR_draco_mesh_compression or plain accessors.
#include <draco/compression/draco_compression_options.h>
#include <draco/core/decoder_buffer.h>
#include <draco/core/encoder_buffer.h>
#include <draco/io/gltf_decoder.h>
#include <draco/io/gltf_encoder.h>

#include <cstdint>
#include <cstring>
#include <string>

#include "core/io/draco_mesh.h"
#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

uint32_t le32(std::string_view s, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);  // glTF is little-endian, as is every target we build for
  return v;
}

/// The 12-byte GLB header: magic "glTF", version 2, total length = the input's size.
void check_glb_header(std::string_view bytes) {
  if (bytes.empty()) throw InvalidInput("glTF: empty input");
  if (bytes.size() < 20)
    throw InvalidInput("glTF: " + std::to_string(bytes.size()) +
                       " bytes, too short for a binary glTF (.glb) header");
  if (bytes.substr(0, 4) != "glTF")
    throw InvalidInput(
        "glTF: not a binary glTF file (no 'glTF' magic; JSON .gltf files are not supported, "
        "convert them to .glb)");
  const uint32_t version = le32(bytes, 4), length = le32(bytes, 8);
  if (version != 2)
    throw InvalidInput("glTF: container version " + std::to_string(version) + ", need 2");
  if (length != bytes.size())
    throw InvalidInput("glTF: header says " + std::to_string(length) + " bytes, the file has " +
                       std::to_string(bytes.size()) + " (truncated?)");
}

}  // namespace

TriMesh decode_glb(std::string_view bytes, const DecodeOptions& options, DecodeReport* report) {
  check_glb_header(bytes);
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  draco::GltfDecoder decoder;
  auto decoded = decoder.DecodeFromBuffer(&buffer);
  if (!decoded.ok()) throw InvalidInput("glTF: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> dm = std::move(decoded).value();
  // The decoder joins all primitives and applies the node transforms; points split by
  // normals or texture seams share a position value and so one vertex.
  return from_draco_mesh(*dm, options, report, "glTF");
}

std::string encode_glb(const TriMesh& mesh, const EncodeOptions& options) {
  const int bits = options.draco_quantization_bits;
  const int level = options.draco_compression_level;
  if (bits < 0 || bits > 30)
    throw InvalidInput("draco_quantization_bits = " + std::to_string(bits) +
                       ": must be 0 (no quantization) or 1..30");
  if (level < 0 || level > 10)
    throw InvalidInput("draco_compression_level = " + std::to_string(level) +
                       ": must be in 0..10");
  const std::unique_ptr<draco::Mesh> dm = to_draco_mesh(mesh, "glTF encode");
  if (options.glb_draco) {
    draco::DracoCompressionOptions compression;
    compression.compression_level = level;
    compression.quantization_position.SetQuantizationBits(bits);
    dm->SetCompressionEnabled(true);
    dm->SetCompressionOptions(compression);
  }
  draco::GltfEncoder encoder;
  draco::EncoderBuffer out;
  const draco::Status status = encoder.EncodeToBuffer(*dm, &out);
  if (!status.ok()) throw InvalidInput("glTF encode: " + status.error_msg_string());
  return std::string(out.data(), out.size());
}

}  // namespace remesh::io::detail

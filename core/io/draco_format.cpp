// Draco decode/encode through libdraco (positions only, triangle meshes only).
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/io/draco_mesh.h"
#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

/// Reads the start of a Draco file far enough to know the claimed face and vertex counts, so
/// that they are checked before libdraco allocates for them (its edgebreaker decoder sizes
/// the corner table from the header's num_faces before reading a symbol).
/// Layout (draco 1.5 sources, bitstream <= 2.2): "DRACO", major, minor, encoder type
/// (0 point cloud, 1 triangular mesh), encoder method (0 sequential, 1 edgebreaker), flags
/// (u16; 0x8000 = metadata follows, skipped here); then the connectivity:
///   sequential: num_faces, num_points (u32 each before 2.2, varints from 2.2);
///   edgebreaker: traverser type (u8), [2.0, 2.1: varint num_new_vertices],
///                num_encoded_vertices, num_faces (u32 before 2.0, else varints).
/// Returns false (counts unknown, libdraco decides) for layouts not covered.
class DracoHeader {
 public:
  explicit DracoHeader(std::string_view s) : s_(s) {}

  bool parse(uint64_t& faces, uint64_t& points) {
    if (s_.size() < 11 || s_.substr(0, 5) != "DRACO") return false;
    pos_ = 5;
    uint8_t major = 0, minor = 0, type = 0, method = 0;
    uint16_t flags = 0;
    if (!u8(major) || !u8(minor) || !u8(type) || !u8(method) || !u16(flags)) return false;
    if (type != 1) return false;
    const int version = major * 256 + minor;
    if (flags & 0x8000) {
      if (version < 0x0200) return false;  // metadata layout of 1.x not covered
      uint64_t n_att = 0;
      if (!varint(n_att) || n_att > s_.size()) return false;
      for (uint64_t i = 0; i < n_att; ++i) {
        uint64_t id = 0;
        if (!varint(id) || !skip_metadata(0)) return false;
      }
      if (!skip_metadata(0)) return false;
    }
    if (method == 0) {  // sequential
      if (version < 0x0202) return u32(faces) && u32(points);
      return varint(faces) && varint(points);
    }
    if (method == 1) {  // edgebreaker
      uint8_t traverser = 0;
      if (!u8(traverser)) return false;
      if (version < 0x0200) return u32(points) && u32(faces);
      uint64_t new_vertices = 0;
      if (version < 0x0202 && !varint(new_vertices)) return false;
      return varint(points) && varint(faces);
    }
    return false;
  }

 private:
  bool u8(uint8_t& v) {
    if (pos_ + 1 > s_.size()) return false;
    v = static_cast<uint8_t>(s_[pos_++]);
    return true;
  }
  bool u16(uint16_t& v) {
    uint8_t a = 0, b = 0;
    if (!u8(a) || !u8(b)) return false;
    v = static_cast<uint16_t>(a | (b << 8));
    return true;
  }
  bool u32(uint64_t& v) {
    v = 0;
    for (int k = 0; k < 4; ++k) {
      uint8_t b = 0;
      if (!u8(b)) return false;
      v |= uint64_t{b} << (8 * k);
    }
    return true;
  }
  bool varint(uint64_t& v) {
    v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      uint8_t b = 0;
      if (!u8(b)) return false;
      v |= uint64_t{b & 0x7Fu} << shift;
      if (!(b & 0x80)) return true;
    }
    return false;
  }
  bool skip(uint64_t n) {
    if (n > s_.size() - pos_) return false;
    pos_ += n;
    return true;
  }
  /// Metadata element: varint entries, each (u8 size, key, u8 size, value); varint
  /// sub-metadata, each (u8 size, name, element).
  bool skip_metadata(int depth) {
    if (depth > 32) return false;
    uint64_t n = 0;
    if (!varint(n) || n > s_.size()) return false;
    for (uint64_t i = 0; i < n; ++i) {
      uint8_t a = 0, b = 0;
      if (!u8(a) || !skip(a) || !u8(b) || !skip(b)) return false;
    }
    if (!varint(n) || n > s_.size()) return false;
    for (uint64_t i = 0; i < n; ++i) {
      uint8_t a = 0;
      if (!u8(a) || !skip(a) || !skip_metadata(depth + 1)) return false;
    }
    return true;
  }

  std::string_view s_;
  size_t pos_ = 0;
};

}  // namespace

void check_position_attribute(const draco::PointAttribute& pos, const std::string& what) {
  if (pos.num_components() < 3)
    throw InvalidInput(what + ": POSITION attribute has " + std::to_string(pos.num_components()) +
                       " components, need 3");
  // Numeric positions only: libdraco converts a bool attribute by loading its bytes as bool,
  // undefined behaviour for any byte other than 0 and 1 (found by draco_fuzz).
  const draco::DataType dt = pos.data_type();
  if (dt == draco::DT_BOOL || dt <= draco::DT_INVALID || dt >= draco::DT_TYPES_COUNT)
    throw InvalidInput(what + ": POSITION attribute has data type " + std::to_string(dt) +
                       (dt == draco::DT_BOOL ? " (bool)" : "") + ", need a numeric type");
}

TriMesh from_draco_mesh(const draco::Mesh& dm, const DecodeOptions& options, DecodeReport* report,
                        const char* what) {
  const draco::PointAttribute* pos = dm.GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (pos == nullptr) throw InvalidInput(std::string(what) + ": mesh has no POSITION attribute");
  check_position_attribute(*pos, what);
  // Vertices are the unique position values: points split only by other attributes
  // (normals, texture seams) map to one vertex.
  const int64_t nv = static_cast<int64_t>(pos->size());
  const int64_t nf = static_cast<int64_t>(dm.num_faces());
  check_limits(nv, nf, options, what);
  if (nf == 0) throw InvalidInput(std::string(what) + ": no faces (" + std::to_string(nv) + " vertices)");
  std::vector<Vec3> points(static_cast<size_t>(nv));
  for (int64_t i = 0; i < nv; ++i) {
    float v[3] = {0, 0, 0};
    if (!pos->ConvertValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), 3, v))
      throw InvalidInput(std::string(what) + ": cannot read position " + std::to_string(i));
    points[static_cast<size_t>(i)] = Vec3(v[0], v[1], v[2]);
    if (!points[static_cast<size_t>(i)].allFinite())
      throw InvalidInput(std::string(what) + ": vertex " + std::to_string(i) + ": non-finite coordinate");
  }
  Triangles triangles(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f) {
    const auto& face = dm.face(draco::FaceIndex(static_cast<uint32_t>(f)));
    for (int k = 0; k < 3; ++k)
      triangles[static_cast<size_t>(f)][k] = static_cast<int>(pos->mapped_index(face[k]).value());
  }
  const auto where = [what](size_t t) { return std::string(what) + " face " + std::to_string(t); };
  return build_mesh(points, triangles, where, 0, report, nullptr, options.repair);
}

void check_draco_options(const EncodeOptions& options) {
  const int bits = options.draco_quantization_bits;
  const int level = options.draco_compression_level;
  if (bits < 0 || bits > 30)
    throw InvalidInput("draco_quantization_bits = " + std::to_string(bits) +
                       ": must be 0 (no quantization) or 1..30");
  if (level < 0 || level > 10)
    throw InvalidInput("draco_compression_level = " + std::to_string(level) +
                       ": must be in 0..10");
}

std::unique_ptr<draco::Mesh> to_draco_mesh(const TriMesh& mesh, const char* what) {
  require_no_deleted(mesh);
  if (mesh.n_faces() == 0) throw InvalidInput(std::string(what) + ": mesh has no faces");
  const auto nv = static_cast<uint32_t>(mesh.n_vertices());

  auto dm_ptr = std::make_unique<draco::Mesh>();
  draco::Mesh& dm = *dm_ptr;
  draco::GeometryAttribute ga;
  ga.Init(draco::GeometryAttribute::POSITION, nullptr, 3, draco::DT_FLOAT32, false,
          sizeof(float) * 3, 0);
  const int att_id = dm.AddAttribute(ga, /*identity_mapping=*/true, nv);
  draco::PointAttribute* pa = dm.attribute(att_id);
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    const float x[3] = {static_cast<float>(p[0]), static_cast<float>(p[1]),
                        static_cast<float>(p[2])};
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      throw InvalidInput(std::string(what) + ": vertex " + std::to_string(v.idx()) +
                         ": coordinate not finite in float32");
    pa->SetAttributeValue(draco::AttributeValueIndex(static_cast<uint32_t>(v.idx())), x);
  }
  dm.set_num_points(nv);
  dm.SetNumFaces(mesh.n_faces());
  for (auto f : mesh.faces()) {
    draco::Mesh::Face face;
    int k = 0;
    for (auto v : mesh.fv_range(f)) face[k++] = draco::PointIndex(static_cast<uint32_t>(v.idx()));
    dm.SetFace(draco::FaceIndex(static_cast<uint32_t>(f.idx())), face);
  }

  return dm_ptr;
}

std::unique_ptr<draco::Mesh> decode_draco_mesh(std::string_view bytes, const DecodeOptions& options,
                                               const std::string& what) {
  if (bytes.empty()) throw InvalidInput(what + ": empty input");
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok()) throw InvalidInput(what + ": " + type.status().error_msg_string());
  if (type.value() == draco::POINT_CLOUD)
    throw InvalidInput(what + " point cloud, not a triangle mesh");
  if (type.value() != draco::TRIANGULAR_MESH)
    throw InvalidInput(what + ": unsupported geometry type, not a triangle mesh");
  // Claimed counts before libdraco allocates for them: the explicit limits, and a bound from
  // the input size (edgebreaker takes ~1-2 bits per face on regular meshes; 1000 faces per
  // byte, at least 1e6, is far beyond what a real file reaches).
  // A header whose layout the check does not cover is refused: libdraco would size its
  // tables from counts nobody checked (draco_fuzz: a 589-byte bitstream-1.2 file with the
  // metadata flag made the corner table take more than 2 GB).
  uint64_t claimed_faces = 0, claimed_points = 0;
  if (!DracoHeader(bytes).parse(claimed_faces, claimed_points)) {
    const auto byte = [&](size_t i) { return i < bytes.size() ? static_cast<uint8_t>(bytes[i]) : 0; };
    throw InvalidInput(what + ": header of bitstream " + std::to_string(byte(5)) + "." +
                       std::to_string(byte(6)) +
                       ((byte(9) | (byte(10) << 8)) & 0x8000 ? " with metadata" : "") +
                       " is truncated or not supported (re-encode with draco 1.4 or later)");
  }
  {
    constexpr uint64_t kMaxClaim = uint64_t{1} << 40;
    // Only the face limit here: encoded points may exceed the unique positions that the
    // vertex limit counts (checked after decoding).
    check_limits(0, static_cast<int64_t>(std::min(claimed_faces, kMaxClaim)), options, what);
    const uint64_t bound = std::max<uint64_t>(1'000'000, 1000 * uint64_t{bytes.size()});
    if (claimed_faces > bound || claimed_points > bound)
      throw LimitExceeded(what + ": header claims " + std::to_string(claimed_faces) +
                          " faces and " + std::to_string(claimed_points) + " vertices in " +
                          std::to_string(bytes.size()) + " bytes (more than " +
                          std::to_string(bound) + ", 1000 per input byte)");
  }
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) throw InvalidInput(what + ": " + decoded.status().error_msg_string());
  return std::move(decoded).value();
}

TriMesh decode_draco(std::string_view bytes, const DecodeOptions& options, DecodeReport* report) {
  const std::unique_ptr<draco::Mesh> dm = decode_draco_mesh(bytes, options, "Draco");
  return from_draco_mesh(*dm, options, report, "Draco");
}

std::string encode_draco_bytes(const TriMesh& mesh, const EncodeOptions& options,
                               const char* what) {
  check_draco_options(options);
  const int bits = options.draco_quantization_bits;
  const int level = options.draco_compression_level;
  const std::unique_ptr<draco::Mesh> dm_ptr = to_draco_mesh(mesh, what);
  const draco::Mesh& dm = *dm_ptr;
  draco::Encoder encoder;
  if (bits > 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  const int speed = 10 - level;  // as draco_encoder's -cl
  encoder.SetSpeedOptions(speed, speed);
  draco::EncoderBuffer out;
  const draco::Status status = encoder.EncodeMeshToBuffer(dm, &out);
  if (!status.ok()) throw InvalidInput(std::string(what) + ": " + status.error_msg_string());
  return std::string(out.data(), out.size());
}

std::string encode_draco(const TriMesh& mesh, const EncodeOptions& options) {
  return encode_draco_bytes(mesh, options, "Draco encode");
}

}  // namespace remesh::io::detail

// Draco decode/encode through libdraco (positions only, triangle meshes only).
#include <draco/compression/decode.h>
#include <draco/compression/encode.h>
#include <draco/mesh/mesh.h>

#include <cmath>
#include <string>

#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {

TriMesh decode_draco(std::string_view bytes, const DecodeOptions& options, DecodeReport* report) {
  if (bytes.empty()) throw InvalidInput("Draco: empty input");
  draco::DecoderBuffer buffer;
  buffer.Init(bytes.data(), bytes.size());
  const auto type = draco::Decoder::GetEncodedGeometryType(&buffer);
  if (!type.ok()) throw InvalidInput("Draco: " + type.status().error_msg_string());
  if (type.value() == draco::POINT_CLOUD)
    throw InvalidInput("Draco point cloud, not a triangle mesh");
  if (type.value() != draco::TRIANGULAR_MESH)
    throw InvalidInput("Draco: unsupported geometry type, not a triangle mesh");
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok()) throw InvalidInput("Draco: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> dm = std::move(decoded).value();
  const draco::PointAttribute* pos = dm->GetNamedAttribute(draco::GeometryAttribute::POSITION);
  if (pos == nullptr) throw InvalidInput("Draco: mesh has no POSITION attribute");
  if (pos->num_components() < 3)
    throw InvalidInput("Draco: POSITION attribute has " + std::to_string(pos->num_components()) +
                       " components, need 3");
  // Vertices are the unique position values: points split only by other attributes
  // (normals, texture seams) map to one vertex.
  const int64_t nv = static_cast<int64_t>(pos->size());
  const int64_t nf = static_cast<int64_t>(dm->num_faces());
  check_limits(nv, nf, options, "Draco");
  if (nf == 0) throw InvalidInput("Draco: no faces (" + std::to_string(nv) + " vertices)");
  std::vector<Vec3> points(static_cast<size_t>(nv));
  for (int64_t i = 0; i < nv; ++i) {
    float v[3] = {0, 0, 0};
    if (!pos->ConvertValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), 3, v))
      throw InvalidInput("Draco: cannot read position " + std::to_string(i));
    points[static_cast<size_t>(i)] = Vec3(v[0], v[1], v[2]);
    if (!points[static_cast<size_t>(i)].allFinite())
      throw InvalidInput("Draco: vertex " + std::to_string(i) + ": non-finite coordinate");
  }
  Triangles triangles(static_cast<size_t>(nf));
  for (int64_t f = 0; f < nf; ++f) {
    const auto& face = dm->face(draco::FaceIndex(static_cast<uint32_t>(f)));
    for (int k = 0; k < 3; ++k)
      triangles[static_cast<size_t>(f)][k] = static_cast<int>(pos->mapped_index(face[k]).value());
  }
  const auto where = [](size_t t) { return "Draco face " + std::to_string(t); };
  return build_mesh(points, triangles, where, 0, report);
}

std::string encode_draco(const TriMesh& mesh, const EncodeOptions& options) {
  const int bits = options.draco_quantization_bits;
  const int level = options.draco_compression_level;
  if (bits < 0 || bits > 30)
    throw InvalidInput("draco_quantization_bits = " + std::to_string(bits) +
                       ": must be 0 (no quantization) or 1..30");
  if (level < 0 || level > 10)
    throw InvalidInput("draco_compression_level = " + std::to_string(level) +
                       ": must be in 0..10");
  require_no_deleted(mesh);
  if (mesh.n_faces() == 0) throw InvalidInput("Draco encode: mesh has no faces");
  const auto nv = static_cast<uint32_t>(mesh.n_vertices());

  draco::Mesh dm;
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
      throw InvalidInput("Draco encode: vertex " + std::to_string(v.idx()) +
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

  draco::Encoder encoder;
  if (bits > 0) encoder.SetAttributeQuantization(draco::GeometryAttribute::POSITION, bits);
  const int speed = 10 - level;  // as draco_encoder's -cl
  encoder.SetSpeedOptions(speed, speed);
  draco::EncoderBuffer out;
  const draco::Status status = encoder.EncodeMeshToBuffer(dm, &out);
  if (!status.ok()) throw InvalidInput("Draco encode: " + status.error_msg_string());
  return std::string(out.data(), out.size());
}

}  // namespace remesh::io::detail

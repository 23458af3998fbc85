// glTF 2.0 out: one mesh as .glb, plain float32 positions and unsigned indices (with the
// attributes, and one primitive per face group with the library's materials), or its Draco
// bitstream under KHR_draco_mesh_compression (positions only), serialized by tinygltf's
// writer. The reader is gltf_format.cpp.
#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/io/draco_mesh.h"
#include "core/io/gltf_document.h"
#include "core/io/mesh_builder.h"
#include "core/mesh/position_key.h"
#include "core/util/errors.h"

namespace remesh::io::detail {

using namespace gltf;

namespace {

/// The plain (not Draco) GLB content of `mesh`: float32 POSITION (accessor 0, with min/max),
/// NORMAL (unit length; a zero normal becomes +z), COLOR_0 (RGBA float, clamped to [0, 1]) and
/// TEXCOORD_0 (vertex UVs, or corner UVs, for which a vertex is split per distinct UV of its
/// corners) when the mesh has them; one primitive, or with a glTF material library one per
/// face group (in order of first use) with the group's material (none when the group is -1
/// or past the library's materials), and the library's images in the BIN chunk.
template <class Extend>
void write_plain(const TriMesh& mesh, GlbContent& c, Accessor& position, const Extend& extend) {
  const bool corner = has_corner_uvs(mesh);
  const bool vertex_uv = !corner && mesh.has_vertex_texcoords2D();
  const bool normal = mesh.has_vertex_normals(), color = mesh.has_vertex_colors();
  // Output vertices: the mesh's, or (corner UVs) one per (vertex, UV) pair.
  std::vector<int> source;                 // mesh vertex of each output vertex
  std::vector<Eigen::Vector2d> uv;         // its UV (when any)
  std::vector<std::array<uint32_t, 3>> face;  // output vertices of each face
  face.reserve(mesh.n_faces());
  if (corner) {
    const auto uvs = corner_uvs(mesh);
    std::unordered_map<std::string, uint32_t> index;
    for (auto f : mesh.faces()) {
      std::array<uint32_t, 3> t{};
      size_t i = 0;
      for (auto v : mesh.fv_range(f)) {
        const Eigen::Vector2d& w = uvs[static_cast<size_t>(f.idx())][i];
        std::string key(sizeof(int) + 2 * sizeof(double), '\0');
        const int vi = v.idx();
        std::memcpy(key.data(), &vi, sizeof vi);
        std::memcpy(key.data() + sizeof vi, w.data(), 2 * sizeof(double));
        const auto [it, added] = index.try_emplace(std::move(key), static_cast<uint32_t>(source.size()));
        if (added) {
          source.push_back(vi);
          uv.push_back(w);
        }
        t[i++] = it->second;
      }
      face.push_back(t);
    }
  } else {
    for (auto v : mesh.vertices()) {
      source.push_back(v.idx());
      if (vertex_uv) uv.push_back(mesh.texcoord2D(v));
    }
    for (auto f : mesh.faces()) {
      std::array<uint32_t, 3> t{};
      size_t i = 0;
      for (auto v : mesh.fv_range(f)) t[i++] = static_cast<uint32_t>(v.idx());
      face.push_back(t);
    }
  }
  const size_t nv = source.size();
  // Vertex attributes, one tightly packed float view each.
  const auto add_view = [&](const std::vector<float>& data, int target) {
    const size_t at = c.bin.size();
    c.bin.resize(at + 4 * data.size());
    std::memcpy(c.bin.data() + at, data.data(), 4 * data.size());
    c.buffer_views.push_back({0, at, 4 * data.size(), 0, target});
    return static_cast<int>(c.buffer_views.size() - 1);
  };
  std::vector<float> data(3 * nv);
  for (size_t i = 0; i < nv; ++i) {
    const Vec3& p = mesh.point(VertexHandle(source[i]));
    const float x[3] = {static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2])};
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      throw InvalidInput("glTF encode: vertex " + std::to_string(source[i]) +
                         ": coordinate not finite in float32");
    std::copy(x, x + 3, data.begin() + static_cast<std::ptrdiff_t>(3 * i));
    extend(x);
  }
  position.count = nv;
  position.buffer_view = add_view(data, 34962);  // ARRAY_BUFFER
  c.accessors = {position};
  const auto add_attribute = [&](const char* name, const char* type, std::vector<float> values) {
    const int view = add_view(values, 34962);
    c.accessors.push_back({view, 0, kFloat, type, false, nv, {}, {}, std::nullopt});
    c.attributes.emplace_back(name, static_cast<int>(c.accessors.size() - 1));
  };
  if (normal) {
    std::vector<float> n(3 * nv);
    for (size_t i = 0; i < nv; ++i) {
      Eigen::Vector3f x = mesh.normal(VertexHandle(source[i])).cast<float>();
      x = x.allFinite() && x.norm() > 0 ? Eigen::Vector3f(x.normalized()) : Eigen::Vector3f(0, 0, 1);
      std::copy(x.data(), x.data() + 3, n.begin() + static_cast<std::ptrdiff_t>(3 * i));
    }
    add_attribute("NORMAL", "VEC3", std::move(n));
  }
  if (!uv.empty()) {
    std::vector<float> t(2 * nv);
    for (size_t i = 0; i < nv; ++i)
      for (int k = 0; k < 2; ++k) t[2 * i + static_cast<size_t>(k)] = static_cast<float>(uv[i][k]);
    add_attribute("TEXCOORD_0", "VEC2", std::move(t));
  }
  if (color) {
    std::vector<float> rgba(4 * nv);
    for (size_t i = 0; i < nv; ++i) {
      const auto& x = mesh.color(VertexHandle(source[i]));
      for (int k = 0; k < 4; ++k)
        rgba[4 * i + static_cast<size_t>(k)] = std::isfinite(x[k]) ? std::clamp(x[k], 0.0f, 1.0f) : 0.0f;
    }
    add_attribute("COLOR_0", "VEC4", std::move(rgba));
  }
  // Primitives: one per face group (with a glTF library), else one.
  const auto library = material_library(mesh);
  const bool materials = library && !library->gltf_json.empty();
  const std::vector<int> groups = materials ? face_groups(mesh) : std::vector<int>{};
  std::vector<int> order;  // groups in order of first use
  std::map<int, std::vector<size_t>> faces_of;
  for (size_t f = 0; f < face.size(); ++f) {
    const int g = groups.empty() ? -1 : groups[f];
    auto& list = faces_of[g];
    if (list.empty()) order.push_back(g);
    list.push_back(f);
  }
  const bool u16 = nv <= 65535;
  const size_t isize = u16 ? 2 : 4;
  for (int g : order) {
    const auto& list = faces_of[g];
    const size_t at = c.bin.size();
    c.bin.resize(at + isize * 3 * list.size());
    size_t k = 0;
    for (size_t f : list)
      for (uint32_t i : face[f]) {
        const auto s = static_cast<uint16_t>(i);
        std::memcpy(c.bin.data() + at + isize * k++, u16 ? static_cast<const void*>(&s) : &i, isize);
      }
    c.buffer_views.push_back({0, at, isize * 3 * list.size(), 0, 34963});  // ELEMENT_ARRAY_BUFFER
    c.bin.resize((c.bin.size() + 3) / 4 * 4, 0);
    c.accessors.push_back({static_cast<int>(c.buffer_views.size() - 1), 0,
                           u16 ? kUnsignedShort : kUnsignedInt, "SCALAR", false,
                           3 * uint64_t{list.size()}, {}, {}, std::nullopt});
    const bool named = g >= 0 && static_cast<size_t>(g) < library->names.size();
    c.primitives.push_back({static_cast<int>(c.accessors.size() - 1), named ? g : -1});
  }
  if (!materials) return;
  // The images' bytes, one buffer view each.
  c.material_json = library->gltf_json;
  for (size_t i = 0; i < library->gltf_images.size(); ++i) {
    const std::string& bytes = library->gltf_images[i];
    c.image_mime.push_back(i < library->gltf_image_mime.size() ? library->gltf_image_mime[i] : "");
    if (bytes.empty()) {
      c.image_views.push_back(-1);
      continue;
    }
    const size_t at = c.bin.size();
    c.bin.insert(c.bin.end(), bytes.begin(), bytes.end());
    c.buffer_views.push_back({0, at, bytes.size(), 0, 0});
    c.image_views.push_back(static_cast<int>(c.buffer_views.size() - 1));
    c.bin.resize((c.bin.size() + 3) / 4 * 4, 0);
  }
}

}  // namespace

std::string encode_glb(const TriMesh& mesh, const EncodeOptions& options) {
  check_draco_options(options);
  require_no_deleted(mesh);
  if (mesh.n_faces() == 0) throw InvalidInput("glTF encode: mesh has no faces");
  GlbContent c;
  Accessor position{-1, 0, kFloat, "VEC3", false, 0, {}, {}, std::nullopt};
  Accessor indices{-1, 0,  kUnsignedInt, "SCALAR", false, 3 * uint64_t{mesh.n_faces()},
                   {}, {}, std::nullopt};
  const auto extend = [&](const float x[3]) {
    if (position.min.empty()) position.min = position.max = {x[0], x[1], x[2]};
    for (int k = 0; k < 3; ++k) {
      position.min[k] = std::min<double>(position.min[k], x[k]);
      position.max[k] = std::max<double>(position.max[k], x[k]);
    }
  };
  // Draco compression carries positions only here: a mesh with attributes (colours, UVs,
  // normals, materials) is written plain, so that none of them is lost.
  const bool use_draco = options.glb_draco && !has_vertex_fields(mesh) && !has_corner_uvs(mesh) &&
                     !has_face_groups(mesh) && !material_library(mesh);
  if (use_draco) {
    const std::string drc = encode_draco_bytes(mesh, options, "glTF encode");
    // The accessors describe the decoded data (counts, min/max after quantization): decode it.
    draco::DecoderBuffer in;
    in.Init(drc.data(), drc.size());
    draco::Decoder decoder;
    auto decoded = decoder.DecodeMeshFromBuffer(&in);
    if (!decoded.ok())
      throw InvalidInput("glTF encode: Draco: " + decoded.status().error_msg_string());
    const std::unique_ptr<draco::Mesh> dm = std::move(decoded).value();
    const draco::PointAttribute* pos = dm->GetNamedAttribute(draco::GeometryAttribute::POSITION);
    for (uint32_t i = 0; i < pos->size(); ++i) {
      float x[3];
      pos->ConvertValue(draco::AttributeValueIndex(i), 3, x);
      extend(x);
    }
    position.count = dm->num_points();
    indices.count = 3 * uint64_t{dm->num_faces()};
    indices.component_type = dm->num_points() <= 65535 ? kUnsignedShort : kUnsignedInt;
    c.bin.assign(drc.begin(), drc.end());
    c.buffer_views.push_back({0, 0, drc.size(), 0, 0});
    c.draco = DracoExtension{0, static_cast<int>(pos->unique_id())};
    c.accessors = {position, indices};
    return write_glb(c);
  }
  write_plain(mesh, c, position, extend);
  return write_glb(c);
}

}  // namespace remesh::io::detail

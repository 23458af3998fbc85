// glTF 2.0 in and out. Reading (.glb, or .gltf with embedded buffers): gltf::parse (tinygltf)
// gives the document; the scene's node instances (gltf_scene) place each triangle primitive's
// positions (gltf_accessors, or KHR_draco_mesh_compression through libdraco's core decoder)
// in world space, where equal positions become one vertex, and build_mesh builds the mesh;
// TEXCOORD_0 becomes corner UVs, NORMAL / COLOR_0 vertex fields (when per position), the
// primitives' materials face groups, and the document's materials a MaterialLibrary.
// Writing is gltf_writer.cpp.
#include <draco/compression/decode.h>
#include <draco/core/decoder_buffer.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/io/draco_mesh.h"
#include "core/io/gltf_accessors.h"
#include "core/io/gltf_document.h"
#include "core/io/gltf_scene.h"
#include "core/io/mesh_builder.h"
#include "core/mesh/position_key.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

using namespace gltf;

uint32_t le32(std::string_view s, size_t at) {
  uint32_t v = 0;
  std::memcpy(&v, s.data() + at, 4);  // glTF is little-endian, as is every target we build for
  return v;
}

/// A JSON glTF (.gltf): the first character after an optional UTF-8 byte order mark and
/// whitespace is '{'.
bool is_json(std::string_view bytes) {
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
  const size_t at = bytes.find_first_not_of(" \t\r\n");
  return at != std::string_view::npos && bytes[at] == '{';
}

/// The 12-byte GLB header: magic "glTF", version 2, total length = the input's size.
void check_glb_header(std::string_view bytes) {
  if (bytes.size() < 20)
    throw InvalidInput("glTF: " + std::to_string(bytes.size()) +
                       " bytes, too short for a binary glTF (.glb) header");
  if (bytes.substr(0, 4) != "glTF")
    throw InvalidInput("glTF: not a binary glTF file (no 'glTF' magic) nor a JSON glTF (.gltf)");
  const uint32_t version = le32(bytes, 4), length = le32(bytes, 8);
  if (version != 2)
    throw InvalidInput("glTF: container version " + std::to_string(version) + ", need 2");
  if (length != bytes.size())
    throw InvalidInput("glTF: header says " + std::to_string(length) + " bytes, the file has " +
                       std::to_string(bytes.size()) + " (truncated?)");
}

/// Required extensions must be ones whose absence cannot change the geometry we read (the
/// materials and textures are not read).
void check_required_extensions(const Document& doc) {
  for (const std::string& e : doc.extensions_required) {
    const bool ok = e == "KHR_draco_mesh_compression" || e == "KHR_mesh_quantization" ||
                    e.rfind("KHR_materials_", 0) == 0 || e.rfind("KHR_texture_", 0) == 0 ||
                    e == "EXT_texture_webp" || e == "EXT_texture_avif" ||
                    e == "KHR_lights_punctual";
    if (!ok)
      throw InvalidInput(
          "glTF: the file requires the extension " + e +
          ", which this reader does not support (supported: KHR_draco_mesh_compression, "
          "KHR_mesh_quantization; material and texture extensions are ignored)");
  }
}

bool is_triangles(int mode) {
  return mode == kTriangles || mode == kTriangleStrip || mode == kTriangleFan;
}

const char* mode_name(int mode) {
  static const char* const names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
  return mode >= 0 && mode < 4 ? names[mode] : "?";
}

/// Triangles of a TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN sequence of n vertex indices,
/// in the order the glTF specification defines (strips: odd triangles reversed; fans:
/// (v[i+1], v[i+2], v[0])).
template <class Index>
void assemble(int mode, uint64_t n, const Index& v, Triangles& out) {
  if (mode == kTriangles) {
    for (uint64_t i = 0; i + 2 < n; i += 3) out.push_back({v(i), v(i + 1), v(i + 2)});
  } else if (mode == kTriangleStrip) {
    for (uint64_t i = 0; i + 2 < n; ++i)
      out.push_back(i % 2 ? std::array<int, 3>{v(i), v(i + 2), v(i + 1)}
                          : std::array<int, 3>{v(i), v(i + 1), v(i + 2)});
  } else {
    for (uint64_t i = 1; i + 1 < n; ++i) out.push_back({v(i), v(i + 1), v(0)});
  }
}

/// Triangles the primitive claims (from its accessors' counts, before reading anything).
uint64_t claimed_triangles(const Document& doc, const Primitive& p, const std::string& where) {
  const int counted = p.indices >= 0 ? p.indices : p.position;
  const uint64_t n = counted >= 0 ? accessor_at(doc, counted, where).count : 0;
  if (p.mode == kTriangles || p.draco) return n / 3;
  return n >= 3 ? n - 2 : 0;
}

using Positions = std::shared_ptr<const std::vector<Vec3>>;

/// A primitive before placement: positions in its mesh's space (shared by the primitives that
/// use the same POSITION accessor) and triangles indexing them.
struct LocalPrimitive {
  Positions positions;
  Triangles triangles;
  /// TEXCOORD_0 (2 a position), NORMAL (3) and COLOR_0 (4, RGBA) of each position; empty when
  /// the primitive has none.
  std::vector<double> uv, normal, color;
  int material = -1;
};

/// The primitive's TEXCOORD_0, NORMAL and COLOR_0 (VEC3 or VEC4), each with one element per
/// position.
void read_vertex_attributes(const Document& doc, const Primitive& p, const std::string& where,
                            uint64_t& budget, LocalPrimitive& r) {
  const size_t nv = r.positions->size();
  const auto read = [&](int accessor, const char* name, int components, std::vector<double>& out) {
    if (accessor < 0) return;
    out = read_attribute(doc, accessor, where + " " + name, components, budget);
    if (out.size() != nv * static_cast<size_t>(components))
      throw InvalidInput(where + " " + name + " accessor " + std::to_string(accessor) + ": " +
                         std::to_string(out.size() / static_cast<size_t>(components)) +
                         " elements for " + std::to_string(nv) + " positions");
  };
  read(p.texcoord0, "TEXCOORD_0", 2, r.uv);
  read(p.normal, "NORMAL", 3, r.normal);
  if (p.color0 >= 0) {
    const bool rgb = accessor_at(doc, p.color0, where + " COLOR_0").type == "VEC3";
    std::vector<double> c;
    read(p.color0, "COLOR_0", rgb ? 3 : 4, c);
    if (rgb) {
      r.color.resize(4 * nv);
      for (size_t i = 0; i < nv; ++i) {
        std::copy(c.begin() + static_cast<std::ptrdiff_t>(3 * i),
                  c.begin() + static_cast<std::ptrdiff_t>(3 * i + 3),
                  r.color.begin() + static_cast<std::ptrdiff_t>(4 * i));
        r.color[4 * i + 3] = 1;
      }
    } else {
      r.color = std::move(c);
    }
  }
}

/// `budget`: accessor elements still allowed (gltf_accessors.h); `cache`: positions by accessor.
LocalPrimitive read_plain(const Document& doc, const Primitive& p, const std::string& where,
                          uint64_t& budget, std::map<int, Positions>& cache) {
  LocalPrimitive r;
  Positions& positions = cache[p.position];
  if (!positions)
    positions = std::make_shared<const std::vector<Vec3>>(
        read_positions(doc, p.position, where + " POSITION", budget));
  r.positions = positions;
  r.material = p.material;
  read_vertex_attributes(doc, p, where, budget, r);
  const uint64_t nv = positions->size();
  if (p.indices < 0) {
    if (p.mode == kTriangles && nv % 3)
      throw InvalidInput(where + ": " + std::to_string(nv) +
                         " vertices without indices, not a multiple of 3");
    assemble(
        p.mode, nv, [](uint64_t i) { return static_cast<int>(i); }, r.triangles);
    return r;
  }
  const std::vector<uint32_t> idx = read_indices(doc, p.indices, where, budget);
  if (p.mode == kTriangles && idx.size() % 3)
    throw InvalidInput(where + ": " + std::to_string(idx.size()) + " indices, not a multiple of 3");
  for (size_t i = 0; i < idx.size(); ++i)
    if (idx[i] >= nv)
      throw InvalidInput(where + " indices accessor " + std::to_string(p.indices) + ": index " +
                         std::to_string(i) + " is " + std::to_string(idx[i]) + ", past the " +
                         std::to_string(nv) + " positions");
  assemble(
      p.mode, idx.size(), [&](uint64_t i) { return static_cast<int>(idx[i]); }, r.triangles);
  return r;
}

/// KHR_draco_mesh_compression: the buffer view's bitstream decoded by libdraco (header checked
/// first), POSITION from the extension's attribute id (dequantized as its accessor says),
/// triangles from the decoded faces.
LocalPrimitive read_draco(const Document& doc, const Primitive& p, const std::string& where,
                          const DecodeOptions& options) {
  if (!p.draco_error.empty()) throw InvalidInput(where + ": " + p.draco_error);
  const DracoExtension& d = *p.draco;
  if (d.buffer_view < 0 || static_cast<size_t>(d.buffer_view) >= doc.buffer_views.size())
    throw InvalidInput(where + ": KHR_draco_mesh_compression bufferView " +
                       std::to_string(d.buffer_view) + " does not exist (" +
                       std::to_string(doc.buffer_views.size()) + " buffer views)");
  const BufferView& v = doc.buffer_views[static_cast<size_t>(d.buffer_view)];
  const auto& buffer = doc.buffers.at(static_cast<size_t>(v.buffer));  // parse() checked the range
  const std::string_view bytes(reinterpret_cast<const char*>(buffer.data()) + v.byte_offset,
                               static_cast<size_t>(v.byte_length));
  const std::string what = where + ": Draco";
  const std::unique_ptr<draco::Mesh> dm = decode_draco_mesh(bytes, options, what);
  const draco::PointAttribute* pos =
      dm->GetAttributeByUniqueId(static_cast<uint32_t>(std::max(d.position_id, 0)));
  if (d.position_id < 0 || pos == nullptr)
    throw InvalidInput(what + ": no attribute with the id " + std::to_string(d.position_id) +
                       " that KHR_draco_mesh_compression gives for POSITION");
  check_position_attribute(*pos, what);
  const Accessor* acc =
      p.position >= 0 ? &accessor_at(doc, p.position, where + " POSITION") : nullptr;
  std::vector<Vec3> positions(pos->size());
  for (size_t i = 0; i < positions.size(); ++i) {
    double x[3] = {0, 0, 0};
    if (!pos->ConvertValue(draco::AttributeValueIndex(static_cast<uint32_t>(i)), 3, x))
      throw InvalidInput(what + ": cannot read position " + std::to_string(i));
    for (int k = 0; k < 3; ++k)
      positions[i][k] = acc ? dequantize(x[k], acc->component_type, acc->normalized) : x[k];
    if (!positions[i].allFinite())
      throw InvalidInput(what + ": position " + std::to_string(i) + " is not finite");
  }
  LocalPrimitive r;
  r.triangles.resize(dm->num_faces());
  for (uint32_t f = 0; f < dm->num_faces(); ++f)
    for (int k = 0; k < 3; ++k) {
      const uint32_t value = pos->mapped_index(dm->face(draco::FaceIndex(f))[k]).value();
      if (value >= positions.size())
        throw InvalidInput(what + ": face " + std::to_string(f) + " maps to position " +
                           std::to_string(value) + ", past the " +
                           std::to_string(positions.size()));
      r.triangles[f][k] = static_cast<int>(value);
    }
  r.material = p.material;
  // TEXCOORD_0, NORMAL, COLOR_0: per Draco point, so the local vertices become the points
  // (each at its position's value; the scene soup welds equal positions again).
  const auto attribute = [&](int id, const char* name, int components) -> const draco::PointAttribute* {
    if (id < 0) return nullptr;
    const draco::PointAttribute* a = dm->GetAttributeByUniqueId(static_cast<uint32_t>(id));
    if (a == nullptr || a->num_components() < components - (components == 4 ? 1 : 0) ||
        a->num_components() > components)
      throw InvalidInput(what + ": no " + name + " attribute of " + std::to_string(components) +
                         " components with the id " + std::to_string(id));
    return a;
  };
  const draco::PointAttribute* uv = attribute(d.texcoord0_id, "TEXCOORD_0", 2);
  const draco::PointAttribute* normal = attribute(d.normal_id, "NORMAL", 3);
  const draco::PointAttribute* color = attribute(d.color0_id, "COLOR_0", 4);
  if (uv || normal || color) {
    const uint32_t n = dm->num_points();
    std::vector<Vec3> at_points(n);
    const auto read = [&](const draco::PointAttribute* a, const char* name, int components,
                          std::vector<double>& out) {
      if (!a) return;
      out.assign(static_cast<size_t>(n) * static_cast<size_t>(components), 0.0);
      if (components == 4)
        for (uint32_t i = 0; i < n; ++i) out[4 * i + 3] = 1;  // RGB: alpha 1
      for (uint32_t i = 0; i < n; ++i) {
        double x[4] = {0, 0, 0, 1};
        if (!a->ConvertValue(a->mapped_index(draco::PointIndex(i)), a->num_components(), x))
          throw InvalidInput(what + ": cannot read " + name + " of point " + std::to_string(i));
        for (int k = 0; k < a->num_components(); ++k) {
          if (!std::isfinite(x[k]))
            throw InvalidInput(what + ": " + name + " of point " + std::to_string(i) + " is not finite");
          out[static_cast<size_t>(i) * static_cast<size_t>(components) + static_cast<size_t>(k)] = x[k];
        }
      }
    };
    read(uv, "TEXCOORD_0", 2, r.uv);
    read(normal, "NORMAL", 3, r.normal);
    read(color, "COLOR_0", 4, r.color);
    for (uint32_t i = 0; i < n; ++i) {
      const uint32_t value = pos->mapped_index(draco::PointIndex(i)).value();
      if (value >= positions.size())
        throw InvalidInput(what + ": point " + std::to_string(i) + " maps to position " +
                           std::to_string(value) + ", past the " + std::to_string(positions.size()));
      at_points[i] = positions[value];
    }
    for (uint32_t f = 0; f < dm->num_faces(); ++f)
      for (int k = 0; k < 3; ++k) r.triangles[f][k] = static_cast<int>(dm->face(draco::FaceIndex(f))[k].value());
    positions = std::move(at_points);
  }
  r.positions = std::make_shared<const std::vector<Vec3>>(std::move(positions));
  return r;
}

/// The scene as one triangle soup: world positions welded (equal positions are one vertex),
/// each instance's triangles appended (reversed for mirrored instances, which glTF defines
/// as clockwise).
class SceneSoup {
 public:
  explicit SceneSoup(const DecodeOptions& options) : options_(options) {}

  void add(const Instance& inst, int prim, const LocalPrimitive& local) {
    segments_.push_back({triangles.size(), inst.node, inst.mesh, prim});
    const std::vector<Vec3>& positions = *local.positions;
    std::vector<int> vertex(positions.size(), -1);  // local index -> welded vertex
    // Normals go to world space by the inverse transpose (then unit length again).
    const Eigen::Matrix3d normal_map = inst.world.topLeftCorner<3, 3>().inverse().transpose();
    for (const auto& t : local.triangles) {
      std::array<int, 3> w{};
      std::array<size_t, 3> c{};  // the local vertex of each corner
      for (size_t k = 0; k < 3; ++k) {
        c[k] = static_cast<size_t>(t[k]);
        int& v = vertex[c[k]];
        if (v < 0) v = weld(inst, prim, positions[c[k]]);
        w[k] = v;
      }
      if (inst.mirrored) {
        std::swap(w[1], w[2]);
        std::swap(c[1], c[2]);
      }
      triangles.push_back(w);
      groups.push_back(local.material);
      for (size_t k = 0; k < 3; ++k) {
        const size_t i = c[k];
        if (local.uv.empty()) {
          ++no_uv;
          corner_uv.emplace_back(0, 0);
        } else {
          corner_uv.emplace_back(local.uv[2 * i], local.uv[2 * i + 1]);
        }
        if (local.normal.empty()) {
          ++no_normal;
          corner_normal.emplace_back(0, 0, 0);
        } else {
          Vec3 n = normal_map * Vec3(local.normal[3 * i], local.normal[3 * i + 1], local.normal[3 * i + 2]);
          if (n.norm() > 0) n.normalize();
          corner_normal.push_back(n);
        }
        if (local.color.empty()) {
          ++no_color;
          corner_color.emplace_back(0, 0, 0, 0);
        } else {
          corner_color.emplace_back(local.color[4 * i], local.color[4 * i + 1],
                                    local.color[4 * i + 2], local.color[4 * i + 3]);
        }
      }
    }
  }

  /// "glTF node 3 (mesh 1 primitive 0) triangle 5" for triangle t of the soup.
  std::string where(size_t t) const {
    auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                               [](size_t x, const Segment& s) { return x < s.first; });
    const Segment& s = *(it - 1);
    return "glTF node " + std::to_string(s.node) + " (mesh " + std::to_string(s.mesh) +
           " primitive " + std::to_string(s.prim) + ") triangle " + std::to_string(t - s.first);
  }

  std::vector<Vec3> points;
  Triangles triangles;
  int64_t corners_welded = 0;  ///< instance vertices merged into an equal earlier position
  /// Per triangle: its primitive's material; per corner: TEXCOORD_0, NORMAL (world space) and
  /// COLOR_0, zero where its primitive has none (counted).
  std::vector<int> groups;
  std::vector<Eigen::Vector2d> corner_uv;
  std::vector<Vec3> corner_normal;
  std::vector<Eigen::Vector4d> corner_color;
  int64_t no_uv = 0, no_normal = 0, no_color = 0;

 private:
  struct Segment {
    size_t first;
    int node, mesh, prim;
  };
  int weld(const Instance& inst, int prim, const Vec3& p) {
    const Vec3 w = (inst.world * p.homogeneous()).head<3>();
    if (!w.allFinite())
      throw InvalidInput("glTF: node " + std::to_string(inst.node) + " (mesh " +
                         std::to_string(inst.mesh) + " primitive " + std::to_string(prim) +
                         "): a world position is not finite");
    const auto [it, inserted] = index_.try_emplace(PositionKey(w), static_cast<int>(points.size()));
    if (!inserted) {
      ++corners_welded;
      return it->second;
    }
    if (options_.max_vertices > 0 && static_cast<int64_t>(points.size()) >= options_.max_vertices)
      throw LimitExceeded(
          "glTF: more than max_vertices = " + std::to_string(options_.max_vertices) +
          " vertices (at node " + std::to_string(inst.node) + ")");
    points.push_back(w);
    return it->second;
  }

  const DecodeOptions& options_;
  std::vector<Segment> segments_;
  std::unordered_map<PositionKey, int, PositionKeyHash> index_;
};

/// The soup's normals and colours per point (a point's corners must agree), and what is
/// dropped as a warning: a field some corners lack, or one that differs between the corners of
/// a point (a normal crease, a colour seam).
VertexFields point_fields(const SceneSoup& soup, std::vector<std::string>& warnings) {
  VertexFields f;
  const size_t nc = 3 * soup.triangles.size();
  const auto consistent = [&](const auto& values, int64_t missing, const char* name) {
    if (missing == static_cast<int64_t>(nc)) return false;
    if (missing > 0) {
      warnings.push_back("glTF: " + std::to_string(missing) + " of " + std::to_string(nc) +
                         " triangle corners have no " + name + " (their primitives lack it); " +
                         name + "s are not kept");
      return false;
    }
    std::vector<int> first(soup.points.size(), -1);
    int64_t differ = 0;
    for (size_t c = 0; c < nc; ++c) {
      int& f0 = first[static_cast<size_t>(soup.triangles[c / 3][c % 3])];
      if (f0 < 0) f0 = static_cast<int>(c);
      else if (values[c] != values[static_cast<size_t>(f0)]) ++differ;
    }
    if (differ > 0)
      warnings.push_back("glTF: " + std::to_string(differ) + " triangle corners have another " +
                         name + " than an earlier corner at their position; " + name +
                         "s are not kept (only per-vertex " + name + "s are read)");
    return differ == 0;
  };
  f.color = consistent(soup.corner_color, soup.no_color, "COLOR_0");
  f.normal = consistent(soup.corner_normal, soup.no_normal, "NORMAL");
  if (f.empty()) return f;
  f.values.assign(soup.points.size() * static_cast<size_t>(f.channels()), 0.0);
  for (size_t c = 0; c < nc; ++c) {
    double* r = f.row(static_cast<size_t>(soup.triangles[c / 3][c % 3]));
    if (f.color)
      for (int k = 0; k < 4; ++k) *r++ = soup.corner_color[c][k];
    if (f.normal)
      for (int k = 0; k < 3; ++k) *r++ = soup.corner_normal[c][k];
  }
  return f;
}

std::string primitive_name(int mesh, int prim) {
  return "glTF: mesh " + std::to_string(mesh) + " primitive " + std::to_string(prim);
}

}  // namespace

TriMesh decode_glb(std::string_view bytes, const DecodeOptions& options, DecodeReport* report) {
  if (bytes.empty()) throw InvalidInput("glTF: empty input");
  const bool json = is_json(bytes);
  if (!json) check_glb_header(bytes);
  const Document doc = parse(bytes, !json);
  check_required_extensions(doc);
  const std::vector<Instance> instances = scene_instances(doc);

  // Counts first: the triangles every instance claims, against the limits, before reading.
  const uint64_t bound = std::max<uint64_t>(1'000'000, 1000 * uint64_t{bytes.size()});
  uint64_t claimed = 0;
  std::vector<std::string> skipped;
  std::map<std::pair<int, int>, bool> seen;
  for (const Instance& inst : instances) {
    const auto& prims = doc.meshes[static_cast<size_t>(inst.mesh)].primitives;
    for (size_t pi = 0; pi < prims.size(); ++pi) {
      const Primitive& p = prims[pi];
      const std::string where = primitive_name(inst.mesh, static_cast<int>(pi));
      if (p.mode < kPoints || p.mode > kTriangleFan)
        throw InvalidInput(where + ": mode " + std::to_string(p.mode) +
                           " is not a glTF primitive mode");
      if (!is_triangles(p.mode)) {
        if (!seen[{inst.mesh, static_cast<int>(pi)}])
          skipped.push_back("mesh " + std::to_string(inst.mesh) + " primitive " +
                            std::to_string(pi) + " (" + mode_name(p.mode) + ")");
        seen[{inst.mesh, static_cast<int>(pi)}] = true;
        continue;
      }
      if (p.position < 0) throw InvalidInput(where + ": no POSITION attribute");
      claimed += claimed_triangles(doc, p, where);
      if (claimed > bound)
        throw LimitExceeded("glTF: the scene claims more than " + std::to_string(bound) +
                            " triangles (1000 per input byte) at node " +
                            std::to_string(inst.node));
    }
  }
  check_limits(0, static_cast<int64_t>(claimed), options, "glTF");

  // Each primitive read once, placed once per instance. Accessor elements read: without
  // aliasing at most one per input byte; 4 per byte (and a million zeros) leaves room for
  // accessors that share data while bounding what aliased or view-less ones can allocate.
  uint64_t budget = std::max<uint64_t>(1'000'000, 4 * uint64_t{bytes.size()});
  std::map<std::pair<int, int>, LocalPrimitive> local;
  std::map<int, Positions> positions;
  SceneSoup soup(options);
  for (const Instance& inst : instances) {
    const auto& prims = doc.meshes[static_cast<size_t>(inst.mesh)].primitives;
    for (size_t pi = 0; pi < prims.size(); ++pi) {
      const Primitive& p = prims[pi];
      if (!is_triangles(p.mode)) continue;
      const std::pair<int, int> key{inst.mesh, static_cast<int>(pi)};
      auto it = local.find(key);
      if (it == local.end()) {
        const std::string where = primitive_name(inst.mesh, static_cast<int>(pi));
        it = local
                 .emplace(key, p.draco ? read_draco(doc, p, where, options)
                                       : read_plain(doc, p, where, budget, positions))
                 .first;
      }
      soup.add(inst, static_cast<int>(pi), it->second);
    }
  }
  check_limits(static_cast<int64_t>(soup.points.size()),
               static_cast<int64_t>(soup.triangles.size()), options, "glTF");
  if (soup.triangles.empty())
    throw InvalidInput(skipped.empty()
                           ? "glTF: no triangles in the scene (" +
                                 std::to_string(instances.size()) + " mesh instances)"
                           : "glTF: no triangles in the scene, only points and lines (" +
                                 std::to_string(skipped.size()) + " primitives)");
  TriMesh mesh = build_mesh(
      soup.points, soup.triangles, [&](size_t t) { return soup.where(t); }, 0, report, nullptr,
      options.repair);
  std::vector<std::string> warnings = doc.warnings;
  attach_fields(mesh, point_fields(soup, warnings), soup.points);
  // TEXCOORD_0 as corner UVs (when every primitive has it), materials as face groups.
  if (soup.no_uv > 0 && soup.no_uv < static_cast<int64_t>(soup.corner_uv.size()))
    warnings.push_back("glTF: " + std::to_string(soup.no_uv) + " of " +
                       std::to_string(soup.corner_uv.size()) +
                       " triangle corners have no TEXCOORD_0 (their primitives lack it); "
                       "texture coordinates are not kept");
  const bool uvs = soup.no_uv == 0;
  const bool grouped = std::any_of(soup.groups.begin(), soup.groups.end(), [](int g) { return g >= 0; });
  attach_face_data(mesh, soup.points, soup.triangles,
                   uvs ? soup.corner_uv : std::vector<Eigen::Vector2d>{},
                   grouped ? soup.groups : std::vector<int>{});
  if (!doc.material_json.empty()) {
    auto lib = std::make_shared<MaterialLibrary>();
    lib->names = doc.material_names;
    lib->gltf_json = doc.material_json;
    for (const Image& im : doc.images) lib->gltf_images.emplace_back(im.bytes.begin(), im.bytes.end());
    lib->gltf_image_mime = doc.image_mime;
    lib->gltf_image_mime.resize(lib->gltf_images.size());
    set_material_library(mesh, std::move(lib));
  }
  if (report) {
    report->vertices_welded = soup.corners_welded;
    report->warnings = std::move(warnings);
    if (!skipped.empty()) {
      std::string list;
      for (size_t i = 0; i < skipped.size() && i < 8; ++i) list += (i ? ", " : "") + skipped[i];
      if (skipped.size() > 8) list += ", ...";
      report->warnings.push_back(
          "glTF: " + std::to_string(skipped.size()) +
          " point or line primitives skipped (only triangles are read): " + list);
    }
  }
  return mesh;
}

}  // namespace remesh::io::detail

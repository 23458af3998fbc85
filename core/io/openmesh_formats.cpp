// PLY, OFF, STL through OpenMesh's readers and writers, from and to memory streams.
// OpenMesh's IO header must come before the mesh kernel (tri_mesh.h).
#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <cstring>
#include <sstream>
#include <unordered_map>

#include "core/io/mesh_builder.h"
#include "core/util/errors.h"

namespace remesh::io::detail {
namespace {

struct SoupTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
};
using SoupMesh = OpenMesh::PolyMesh_ArrayKernelT<SoupTraits>;

/// Importer that keeps OpenMesh's vertices but records faces as a polygon list instead of
/// adding them (OpenMesh would silently duplicate vertices of non-manifold faces and drop
/// degenerate ones); the faces are then built with our checks.
class SoupImporter : public OpenMesh::IO::ImporterT<SoupMesh> {
 public:
  explicit SoupImporter(SoupMesh& mesh) : ImporterT<SoupMesh>(mesh) {}
  OpenMesh::FaceHandle add_face(const VHandles& indices) override {
    for (auto vh : indices) corners.push_back(vh.idx());
    offsets.push_back(corners.size());
    return OpenMesh::FaceHandle();  // no face exists in the soup mesh
  }
  size_t n_faces() const override { return offsets.size() - 1; }

  std::vector<int> corners;
  std::vector<size_t> offsets{0};
};

std::string extension(MeshFormat format) {
  std::string s(1, '.');
  s += format_name(format);
  return s;
}

std::string upper(MeshFormat format) {
  std::string s(format_name(format));
  for (char& c : s) c = static_cast<char>(c - 'a' + 'A');
  return s;
}

bool is_binary_stl(std::string_view bytes) {
  if (bytes.size() >= 84) {
    uint32_t n = 0;
    std::memcpy(&n, bytes.data() + 80, 4);
    if (84 + 50 * static_cast<uint64_t>(n) == bytes.size()) return true;
  }
  size_t i = 0;
  while (i < bytes.size() && std::isspace(static_cast<unsigned char>(bytes[i]))) ++i;
  return bytes.substr(i, 5) != "solid";
}

}  // namespace

TriMesh decode_openmesh(std::string_view bytes, MeshFormat format, const DecodeOptions& options,
                        DecodeReport* report) {
  silence_openmesh();
  const std::string name = upper(format);
  if (bytes.empty()) throw InvalidInput(name + ": empty input");
  OpenMesh::IO::Options opt;
  if (format == MeshFormat::stl) {
    if (bytes.size() < 15) throw InvalidInput("STL: input too short");
    if (is_binary_stl(bytes)) opt += OpenMesh::IO::Options::Binary;
  }
  SoupMesh soup;
  SoupImporter importer(soup);
  std::istringstream in{std::string(bytes)};
  if (!OpenMesh::IO::IOManager().read(in, extension(format), importer, opt))
    throw InvalidInput(name + ": OpenMesh's reader failed (malformed or truncated input)");

  const size_t nv_raw = soup.n_vertices();
  std::vector<Vec3> points(nv_raw);
  for (size_t i = 0; i < nv_raw; ++i) {
    const auto& p = soup.point(OpenMesh::VertexHandle(static_cast<int>(i)));
    points[i] = Vec3(p[0], p[1], p[2]);
    if (!points[i].allFinite())
      throw InvalidInput(name + " vertex " + std::to_string(i) + ": non-finite coordinate");
  }
  // STL: weld exact duplicate positions (OpenMesh's STL reader merges within FLT_MIN already;
  // this makes it exact and independent of that).
  std::vector<int> remap;
  if (format == MeshFormat::stl) {
    struct Hash {
      size_t operator()(const Vec3& p) const {
        size_t h = 0;
        for (int k = 0; k < 3; ++k) h = h * 1000003u ^ std::hash<double>()(p[k] + 0.0);
        return h;
      }
    };
    std::unordered_map<Vec3, int, Hash> first;
    first.reserve(nv_raw);
    std::vector<Vec3> welded;
    remap.resize(nv_raw);
    for (size_t i = 0; i < nv_raw; ++i) {
      auto [it, inserted] = first.emplace(points[i], static_cast<int>(welded.size()));
      if (inserted) welded.push_back(points[i]);
      remap[i] = it->second;
    }
    if (report) report->vertices_welded = static_cast<int64_t>(nv_raw - welded.size());
    points = std::move(welded);
  }

  Triangles triangles;
  std::vector<size_t> source_face;  // polygon of each triangle, for messages
  const size_t n_poly = importer.n_faces();
  int64_t polygons = 0;
  Polygons polygon_table;
  for (size_t f = 0; f < n_poly; ++f) {
    const size_t b = importer.offsets[f], e = importer.offsets[f + 1];
    if (e - b < 3)
      throw InvalidInput(name + " face " + std::to_string(f) + ": fewer than 3 vertices");
    auto vid = [&](size_t c) {
      const int i = importer.corners[c];
      return (remap.empty() || i < 0 || static_cast<size_t>(i) >= remap.size()) ? i : remap[i];
    };
    if (e - b > 3) {
      ++polygons;
      std::vector<int> c(e - b);
      for (size_t j = b; j < e; ++j) c[j - b] = vid(j);
      polygon_table.add(c.data(), c.size(), triangles.size());
    }
    for (size_t c = b + 1; c + 1 < e; ++c) {
      triangles.push_back({vid(b), vid(c), vid(c + 1)});
      source_face.push_back(f);
    }
    check_limits(static_cast<int64_t>(points.size()), static_cast<int64_t>(triangles.size()),
                 options, name);
  }
  check_limits(static_cast<int64_t>(points.size()), static_cast<int64_t>(triangles.size()),
               options, name);
  if (triangles.empty())
    throw InvalidInput(name + ": no faces (" + std::to_string(points.size()) +
                       " vertices read; malformed input?)");
  const auto where = [&](size_t t) { return name + " face " + std::to_string(source_face[t]); };
  TriMesh mesh = build_mesh(points, triangles, where, 0, report, &polygon_table);
  if (report) report->polygons_triangulated = polygons;
  return mesh;
}

std::string encode_openmesh(const TriMesh& mesh, MeshFormat format,
                            const EncodeOptions& options) {
  silence_openmesh();
  require_no_deleted(mesh);
  OpenMesh::IO::Options opt;
  if (options.binary && (format == MeshFormat::ply || format == MeshFormat::stl))
    opt += OpenMesh::IO::Options::Binary;
  std::ostringstream out;
  if (!OpenMesh::IO::write_mesh(mesh, out, extension(format), opt, 17))
    throw InvalidInput(upper(format) + " encode: OpenMesh's writer failed");
  return std::move(out).str();
}

}  // namespace remesh::io::detail

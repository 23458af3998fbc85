// glTF TEXCOORD_0 (corner UVs), NORMAL, COLOR_0 and materials (face groups, MaterialLibrary)
// through the reader and the plain GLB writer, on corpus files that glTF-Transform and
// obj2gltf wrote (tests/data/gltf/README.md). With REMESH_GLB_OUT set, the GLBs written are
// also saved there for the Khronos validator (glb_validator_test.sh).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <utility>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/mesh/attributes.h"

namespace remesh::io {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
using V2 = Eigen::Vector2d;
/// Attributes and materials are written in plain GLBs only (a Draco GLB has positions only).
const EncodeOptions kPlain{.draco_quantization_bits = 0, .draco_compression_level = 7, .binary = true, .glb_draco = false};

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string corpus(const std::string& name) {
  return read_file(fs::path(REMESH_REAL_DATA) / "gltf" / name);
}

/// Saves bytes as REMESH_GLB_OUT/name when that is set.
void save(const std::string& name, const std::string& bytes) {
  const char* dir = std::getenv("REMESH_GLB_OUT");
  if (!dir) return;
  fs::create_directories(dir);
  std::ofstream(fs::path(dir) / name, std::ios::binary) << bytes;
}

/// One triangle of a GLB as the file has it, read here from the JSON and BIN chunks (float
/// POSITION and TEXCOORD_0, u16/u32 indices, no node transforms).
struct SourceTriangle {
  std::array<Vec3, 3> p;
  std::array<V2, 3> uv;
  int material;
};

std::vector<SourceTriangle> glb_triangles(const std::string& glb) {
  uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const Json j = Json::parse(glb.substr(20, json_length));
  const char* bin = glb.data() + 20 + json_length + 8;
  for (const Json& n : j["nodes"])
    EXPECT_FALSE(n.contains("matrix") || n.contains("translation") || n.contains("rotation") ||
                 n.contains("scale"));
  const auto element = [&](int accessor, size_t i, int k) -> double {
    const Json& a = j["accessors"][static_cast<size_t>(accessor)];
    const Json& v = j["bufferViews"][a["bufferView"].get<size_t>()];
    const int ct = a["componentType"].get<int>();
    const size_t n = a["type"] == "SCALAR" ? 1 : a["type"] == "VEC2" ? 2 : 3;
    const size_t size = ct == 5123 ? 2 : 4;
    const size_t stride = v.value("byteStride", size * n);
    const char* at = bin + v.value("byteOffset", 0) + a.value("byteOffset", 0) + i * stride +
                     static_cast<size_t>(k) * size;
    if (ct == 5126) {
      float x;
      std::memcpy(&x, at, 4);
      return x;
    }
    if (ct == 5123) {
      uint16_t x;
      std::memcpy(&x, at, 2);
      return x;
    }
    uint32_t x;
    std::memcpy(&x, at, 4);
    return x;
  };
  std::vector<SourceTriangle> out;
  for (const Json& m : j["meshes"])
    for (const Json& prim : m["primitives"]) {
      const int pos = prim["attributes"]["POSITION"], uv = prim["attributes"]["TEXCOORD_0"];
      const int idx = prim["indices"];
      const size_t count = j["accessors"][static_cast<size_t>(idx)]["count"];
      for (size_t t = 0; t < count / 3; ++t) {
        SourceTriangle s;
        s.material = prim.value("material", -1);
        for (size_t c = 0; c < 3; ++c) {
          const auto v = static_cast<size_t>(element(idx, 3 * t + c, 0));
          s.p[c] = Vec3(element(pos, v, 0), element(pos, v, 1), element(pos, v, 2));
          s.uv[c] = V2(element(uv, v, 0), element(uv, v, 1));
        }
        out.push_back(s);
      }
    }
  return out;
}

/// Every face of m is a source triangle (by its positions) with that triangle's UVs on the
/// same corners and its material as the face group.
void expect_source_uvs(const TriMesh& m, const std::vector<SourceTriangle>& src) {
  ASSERT_TRUE(has_corner_uvs(m));
  ASSERT_EQ(m.n_faces(), src.size());
  const auto uv = corner_uvs(m);
  const auto groups = face_groups(m);
  for (auto f : m.faces()) {
    std::array<Vec3, 3> p;
    size_t i = 0;
    for (auto v : m.fv_range(f)) p[i++] = m.point(v);
    const SourceTriangle* match = nullptr;
    for (const auto& s : src) {
      int same = 0;
      for (const Vec3& q : p) same += std::count(s.p.begin(), s.p.end(), q) > 0;
      if (same == 3) match = &s;
    }
    ASSERT_TRUE(match) << "face " << f.idx();
    for (size_t k = 0; k < 3; ++k) {
      const size_t c = static_cast<size_t>(std::find(match->p.begin(), match->p.end(), p[k]) - match->p.begin());
      EXPECT_EQ(uv[static_cast<size_t>(f.idx())][k], match->uv[c]) << "face " << f.idx() << " corner " << k;
    }
    if (match->material >= 0) {
      ASSERT_FALSE(groups.empty());
      EXPECT_EQ(groups[static_cast<size_t>(f.idx())], match->material) << "face " << f.idx();
    }
  }
}

TEST(GltfMaterials, TexturedCubeIsReadWithCornerUvsAndItsMaterial) {
  const std::string glb = corpus("textured_cube.glb");
  DecodeReport r;
  const TriMesh m = decode_mesh(glb, MeshFormat::glb, {}, &r);
  EXPECT_EQ(m.n_vertices(), 8u);
  expect_source_uvs(m, glb_triangles(glb));
  // The normals are per face (24 vertices, 3 normals at each corner of the cube): not
  // per-vertex, dropped with a warning.
  EXPECT_FALSE(m.has_vertex_normals());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("NORMAL"), std::string::npos) << r.warnings[0];
  EXPECT_EQ(face_groups(m), std::vector<int>(12, 0));
  const auto lib = material_library(m);
  ASSERT_TRUE(lib);
  EXPECT_EQ(lib->names, std::vector<std::string>{"checker"});
  const Json j = Json::parse(lib->gltf_json);
  EXPECT_EQ(j["materials"].size(), 1u);
  EXPECT_EQ(j["textures"].size(), 1u);
  EXPECT_EQ(j["samplers"][0]["magFilter"], 9728);
  EXPECT_EQ(j["images"][0]["bufferView"], 0);  // index into gltf_images
  ASSERT_EQ(lib->gltf_images.size(), 1u);
  EXPECT_EQ(lib->gltf_images[0].substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(lib->gltf_image_mime, std::vector<std::string>{"image/png"});
}

TEST(GltfMaterials, DataUriImageBytesAreKeptAndWrittenIntoTheBinChunk) {
  // embedded.gltf: the PNG as a data: URI (the same bytes as checker.png beside it).
  const TriMesh m = decode_mesh(corpus("embedded.gltf"), MeshFormat::glb);
  const auto lib = material_library(m);
  ASSERT_TRUE(lib);
  ASSERT_EQ(lib->gltf_images.size(), 1u);
  EXPECT_EQ(lib->gltf_images[0], corpus("checker.png"));
  EXPECT_EQ(lib->gltf_image_mime[0], "image/png");
  const Json image = Json::parse(lib->gltf_json)["images"][0];
  EXPECT_FALSE(image.contains("uri"));
  EXPECT_EQ(image["bufferView"], 0);
  EXPECT_TRUE(has_corner_uvs(m));
  const std::string out = encode_mesh(m, MeshFormat::glb, kPlain);
  save("embedded_as.glb", out);
  const TriMesh back = decode_mesh(out, MeshFormat::glb);
  ASSERT_TRUE(material_library(back));
  EXPECT_EQ(material_library(back)->gltf_images, lib->gltf_images);
  EXPECT_EQ(corner_uvs(back).size(), corner_uvs(m).size());
}

TEST(GltfMaterials, DracoCompressedPrimitivesHaveTheirUvs) {
  // draco.glb (glTF-Transform's draco(), the scene of quantized.glb): TEXCOORD_0 and NORMAL
  // inside the Draco bitstreams. UVs of a textured cube and sphere lie in [0, 1]; the sphere's
  // corners at one position share a UV except on its seam and at its poles.
  DecodeReport r;
  const TriMesh m = decode_mesh(corpus("draco.glb"), MeshFormat::glb, {}, &r);
  EXPECT_EQ(m.n_faces(), 348u);
  ASSERT_TRUE(has_corner_uvs(m));
  std::set<std::pair<double, double>> distinct;
  for (const auto& face : corner_uvs(m))
    for (const V2& t : face) {
      EXPECT_TRUE(t[0] >= -1e-3 && t[0] <= 1.001 && t[1] >= -1e-3 && t[1] <= 1.001) << t.transpose();
      distinct.emplace(t[0], t[1]);
    }
  EXPECT_GT(distinct.size(), 50u);
  EXPECT_GT(attribute_border_edges(m).size(), 0u);
  EXPECT_EQ(face_groups(m), std::vector<int>(m.n_faces(), 0));
  // The same scene without Draco (quantized.glb): the same number of distinct UVs.
  const TriMesh q = decode_mesh(corpus("quantized.glb"), MeshFormat::glb);
  ASSERT_TRUE(has_corner_uvs(q));
  std::set<std::pair<double, double>> distinct_q;
  for (const auto& face : corner_uvs(q))
    for (const V2& t : face) distinct_q.emplace(t[0], t[1]);
  EXPECT_EQ(distinct.size(), distinct_q.size());
}

TEST(GltfMaterials, TwoMaterialsAreTwoFaceGroups) {
  const std::string glb = corpus("obj2gltf_cube.glb");
  const TriMesh m = decode_mesh(glb, MeshFormat::glb);
  expect_source_uvs(m, glb_triangles(glb));
  const auto g = face_groups(m);
  EXPECT_EQ(std::count(g.begin(), g.end(), 0) + std::count(g.begin(), g.end(), 1), 12);
  EXPECT_GT(std::count(g.begin(), g.end(), 1), 0);
  ASSERT_TRUE(material_library(m));
  EXPECT_EQ(material_library(m)->names, (std::vector<std::string>{"checker", "plain"}));
}

TEST(GltfMaterials, NormalsAndColoursNotPerPositionAreDroppedWithAWarning) {
  // suzanne through obj2gltf: coincident positions (welded into one vertex) with other
  // normals, so the normals are not per vertex.
  DecodeReport r;
  const TriMesh m = decode_mesh(corpus("obj2gltf_suzanne.glb"), MeshFormat::glb, {.repair = true}, &r);
  EXPECT_FALSE(m.has_vertex_normals());
  EXPECT_FALSE(has_corner_uvs(m));
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings.back().find("another NORMAL than an earlier corner"), std::string::npos)
      << r.warnings.back();
  // attributes_extensions: a cube of 24 vertices with COLOR_0 (normalized u8 RGBA) and
  // NORMAL per face corner (TANGENT, TEXCOORD_1 ignored); its material extensions are kept.
  const TriMesh c = decode_mesh(corpus("attributes_extensions.glb"), MeshFormat::glb, {}, &r);
  EXPECT_TRUE(has_corner_uvs(c));
  if (c.has_vertex_colors())
    for (auto v : c.vertices())
      for (int k = 0; k < 4; ++k) {
        const float x = c.color(v)[k] * 255.0f;
        EXPECT_NEAR(x, std::round(x), 1e-3);
      }
  const Json j = Json::parse(material_library(c)->gltf_json);
  EXPECT_EQ(j["extensionsUsed"].size(), 3u);
}

TEST(GltfMaterials, RoundTripKeepsUvsGroupsAndMaterials) {
  for (const char* name : {"textured_cube.glb", "obj2gltf_cube.glb", "attributes_extensions.glb"}) {
    SCOPED_TRACE(name);
    const std::string glb = corpus(name);
    const TriMesh m = decode_mesh(glb, MeshFormat::glb);
    const std::string out = encode_mesh(m, MeshFormat::glb, kPlain);
    save(std::string("roundtrip_") + name, out);
    DecodeReport r;
    const TriMesh back = decode_mesh(out, MeshFormat::glb, {}, &r);
    ASSERT_EQ(back.n_faces(), m.n_faces());
    // The corpus values are float32, so they come back exactly; faces may be reordered by
    // group: compare against the source file again.
    expect_source_uvs(back, glb_triangles(glb));
    const auto la = material_library(m), lb = material_library(back);
    ASSERT_TRUE(la && lb);
    EXPECT_EQ(la->names, lb->names);
    EXPECT_EQ(Json::parse(la->gltf_json), Json::parse(lb->gltf_json));
    EXPECT_EQ(la->gltf_images, lb->gltf_images);
    EXPECT_EQ(la->gltf_image_mime, lb->gltf_image_mime);
    EXPECT_EQ(m.has_vertex_colors(), back.has_vertex_colors());
    EXPECT_EQ(m.has_vertex_normals(), back.has_vertex_normals());
  }
}

TEST(GltfMaterials, ObjCornerUvsColoursAndNormalsAreWrittenAsGlb) {
  // A mesh of our own with every attribute: corner UVs with a seam, colours, normals, two
  // groups and a glTF library made here (one material per group, no textures).
  TriMesh m = decode_mesh(
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0\nvt 0 0.5\n"
      "vn 0 0 1\nf 1/1/1 2/2/1 3/3/1\nf 2/5/1 4/4/1 3/6/1\n",
      MeshFormat::obj);
  ASSERT_TRUE(has_corner_uvs(m));
  VertexFields f = vertex_fields(m);
  ASSERT_TRUE(f.normal && !f.color);
  VertexFields g;
  g.color = g.normal = true;
  for (size_t v = 0; v < 4; ++v) g.values.insert(g.values.end(), {0.25 * double(v), 0.5, 1, 1, 0, 0, 2});
  set_vertex_fields(m, g);  // (drops the corner UVs, as it releases every attribute)
  set_corner_uvs(m, {{V2(0, 0), V2(1, 0), V2(0, 1)}, {V2(0.5, 0), V2(1, 1), V2(0, 0.5)}});
  set_face_groups(m, {1, 0});
  auto lib = std::make_shared<MaterialLibrary>();
  lib->names = {"a", "b"};
  lib->gltf_json = R"({"materials":[{"name":"a"},{"name":"b","doubleSided":true}]})";
  set_material_library(m, lib);
  const std::string out = encode_mesh(m, MeshFormat::glb, kPlain);
  save("attributes.glb", out);
  const TriMesh back = decode_mesh(out, MeshFormat::glb);
  ASSERT_EQ(back.n_faces(), 2u);
  EXPECT_EQ(back.n_vertices(), 4u);  // split per UV in the file, welded again by position
  ASSERT_TRUE(has_corner_uvs(back) && back.has_vertex_colors() && back.has_vertex_normals());
  for (auto v : back.vertices()) {
    const Vec3 p = back.point(v);
    const int i = p == Vec3(0, 0, 0) ? 0 : p == Vec3(1, 0, 0) ? 1 : p == Vec3(0, 1, 0) ? 2 : 3;
    EXPECT_EQ(back.color(v), OpenMesh::Vec4f(0.25f * float(i), 0.5f, 1, 1));
    EXPECT_EQ(back.normal(v), Vec3(0, 0, 1));  // unit length in the file
  }
  // Face of group 1 (the first face) is written in the first primitive: same UVs by corner.
  const auto uv = corner_uvs(back);
  const auto groups = face_groups(back);
  for (auto fh : back.faces()) {
    const bool first = groups[static_cast<size_t>(fh.idx())] == 1;
    const auto want = first ? std::array<V2, 3>{V2(0, 0), V2(1, 0), V2(0, 1)}
                            : std::array<V2, 3>{V2(0.5, 0), V2(1, 1), V2(0, 0.5)};
    EXPECT_EQ(uv[static_cast<size_t>(fh.idx())], want);
  }
  EXPECT_EQ(material_library(back)->names, lib->names);
}

}  // namespace
}  // namespace remesh::io

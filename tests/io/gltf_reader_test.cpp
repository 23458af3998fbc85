// The glTF reader on small hand-made documents: node hierarchy (TRS, matrix, parent chains,
// instancing, mirroring, no scene), strips and fans, and the malformed inputs that must give a
// one-line typed error naming what and where (cycles, two parents, depth, indices, accessor and
// buffer view ranges, truncated integers, external files, limits before allocation).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>

#include "core/io/mesh_io.h"
#include "core/util/errors.h"
#include "tests/io/io_test_util.h"

namespace remesh::io {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

/// A GLB of `doc` (JSON chunk padded with spaces) and `bin` (padded with zeros).
std::string make_glb(const json& doc, std::string bin) {
  std::string js = doc.dump();
  js.resize((js.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  auto u32 = [](size_t v) {
    const auto x = static_cast<uint32_t>(v);
    return std::string(reinterpret_cast<const char*>(&x), 4);
  };
  std::string out = "glTF" + u32(2) + u32(12 + 8 + js.size() + (bin.empty() ? 0 : 8 + bin.size()));
  out += u32(js.size()) + "JSON" + js;
  if (!bin.empty()) out += u32(bin.size()) + std::string("BIN\0", 4) + bin;
  return out;
}

/// The JSON and BIN chunks of a GLB.
std::pair<json, std::string> split_glb(const std::string& glb) {
  uint32_t n = 0, m = 0;
  std::memcpy(&n, glb.data() + 12, 4);
  std::string bin;
  if (glb.size() > 28 + n) {
    std::memcpy(&m, glb.data() + 20 + n, 4);
    bin = glb.substr(28 + n, m);
  }
  return {json::parse(glb.substr(20, n)), bin};
}

/// A unit tetrahedron (outward triangles): float positions, u16 indices, one node.
struct Tetra {
  json doc;
  std::string bin;
  Tetra() {
    const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    const uint16_t t[12] = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
    bin.assign(reinterpret_cast<const char*>(p), 48);
    bin.append(reinterpret_cast<const char*>(t), 24);
    doc = json::parse(R"({
      "asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}], "nodes": [{"mesh": 0}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
      "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3"},
                    {"bufferView": 1, "componentType": 5123, "count": 12, "type": "SCALAR"}],
      "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                      {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
      "buffers": [{"byteLength": 72}]})");
  }
  TriMesh read(const DecodeOptions& o = {}, DecodeReport* r = nullptr) const {
    return decode_mesh(make_glb(doc, bin), MeshFormat::glb, o, r);
  }
  /// The InvalidInput message of reading it ("" and a test failure otherwise).
  std::string error(const DecodeOptions& o = {}) const {
    try {
      read(o);
      ADD_FAILURE() << "read without error: " << doc.dump();
    } catch (const InvalidInput& e) {
      EXPECT_THAT(e.what(), HasSubstr("glTF"));
      return e.what();
    }
    return "";
  }
};

TEST(GltfReader, ReadsTheTetrahedron) {
  const TriMesh m = Tetra().read();
  EXPECT_EQ(m.n_vertices(), 4u);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_NEAR(testing::signed_volume(m), 1.0 / 6, 1e-12);
}

TEST(GltfReader, NodeTransformsParentChainsAndInstances) {
  Tetra t;
  // Root: translation (10, 0, 0) and a 90 degree turn about z; its child scales by 2 and shows
  // the mesh; a second root shows it through a column-major matrix (translation (0, 0, 5)).
  t.doc["scenes"][0]["nodes"] = {0, 2};
  t.doc["nodes"] = json::parse(R"([
    {"translation": [10, 0, 0], "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476], "children": [1]},
    {"scale": [2, 2, 2], "mesh": 0},
    {"matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1], "mesh": 0}])");
  DecodeReport r;
  const TriMesh m = t.read({}, &r);
  EXPECT_EQ(m.n_faces(), 8u);
  EXPECT_EQ(r.faces_read, 8);
  // The child's x (0..2) turns onto y, its y onto -x, then moves by 10 in x: x in 8..10.
  const auto box = testing::bbox(m);
  EXPECT_LE((box.min() - Vec3(0, 0, 0)).norm(), 1e-12) << box.min().transpose();
  EXPECT_LE((box.max() - Vec3(10, 2, 6)).norm(), 1e-12) << box.max().transpose();
  EXPECT_NEAR(testing::signed_volume(m), 8.0 / 6 + 1.0 / 6, 1e-9);
}

TEST(GltfReader, MirroredInstancesKeepOutwardTriangles) {
  Tetra t;
  t.doc["nodes"][0]["scale"] = {-1, 1, 1};
  EXPECT_NEAR(testing::signed_volume(t.read()), 1.0 / 6, 1e-12);
}

TEST(GltfReader, WithoutScenesEveryRootNodeIsRead) {
  Tetra t;
  t.doc.erase("scene");
  t.doc.erase("scenes");
  t.doc["nodes"] =
      json::parse(R"([{"mesh": 0, "children": [1]}, {"mesh": 0, "translation": [3, 0, 0]},
                                   {"mesh": 0, "translation": [0, 3, 0]}])");
  EXPECT_EQ(t.read().n_faces(), 12u);
}

TEST(GltfReader, StripsAndFansAreCounterClockwise) {
  // A unit square as a strip (0 1 2 3) and as a fan (0 1 3 2), non-indexed and indexed.
  const float p[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  const uint8_t fan[4] = {0, 1, 3, 2};
  Tetra t;
  t.bin.assign(reinterpret_cast<const char*>(p), 48);
  t.bin.append(reinterpret_cast<const char*>(fan), 4);
  t.doc["accessors"][1] = {
      {"bufferView", 1}, {"componentType", 5121}, {"count", 4}, {"type", "SCALAR"}};
  t.doc["bufferViews"][1] = {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 4}};
  t.doc["buffers"][0]["byteLength"] = 52;
  t.doc["nodes"] = json::parse(R"([{"mesh": 0}])");
  for (const char* prim : {R"({"attributes": {"POSITION": 0}, "mode": 5})",
                           R"({"attributes": {"POSITION": 0}, "indices": 1, "mode": 6})"}) {
    t.doc["meshes"][0]["primitives"] = json::array({json::parse(prim)});
    DecodeReport r;
    const TriMesh m = t.read({}, &r);
    EXPECT_EQ(r.faces_read, 2) << prim;
    for (auto f : m.faces())
      EXPECT_GT(m.calc_face_normal(f)[2], 0.99) << prim << " face " << f.idx();
  }
}

TEST(GltfReader, PointsAndLinesAreSkippedWithAWarningAndAloneRefused) {
  Tetra t;
  t.doc["meshes"][0]["primitives"].push_back({{"attributes", {{"POSITION", 0}}}, {"mode", 0}});
  DecodeReport r;
  EXPECT_EQ(t.read({}, &r).n_faces(), 4u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("mesh 0 primitive 1 (POINTS)"));
  t.doc["meshes"][0]["primitives"][0]["mode"] = 1;
  EXPECT_THAT(t.error(), HasSubstr("no triangles in the scene, only points and lines"));
  t.doc["meshes"][0]["primitives"][0]["mode"] = 9;
  EXPECT_THAT(t.error(), HasSubstr("mesh 0 primitive 0: mode 9"));
}

TEST(GltfReader, NodeGraphErrorsNameTheNode) {
  Tetra t;
  t.doc["nodes"] = json::parse(R"([{"children": [1]}, {"mesh": 0, "children": [0]}])");
  EXPECT_THAT(t.error(), HasSubstr("node 0 is its own ancestor"));
  t.doc["nodes"] = json::parse(R"([{"children": [1]}, {"children": [1], "mesh": 0}])");
  EXPECT_THAT(t.error(), HasSubstr("node 1 is its own ancestor"));
  t.doc["scenes"][0]["nodes"] = {0, 1};
  t.doc["nodes"] = json::parse(R"([{"children": [2]}, {"children": [2]}, {"mesh": 0}])");
  EXPECT_THAT(t.error(), HasSubstr("node 2 is reached twice (from node 1)"));
  t.doc["scenes"][0]["nodes"] = {0};
  t.doc["nodes"] = json::parse(R"([{"children": [7]}])");
  EXPECT_THAT(t.error(), HasSubstr("node 0: node 7 does not exist (1 nodes)"));
  t.doc["nodes"] = json::array();
  for (int i = 0; i < 300; ++i) t.doc["nodes"].push_back({{"children", {i + 1}}});
  t.doc["nodes"].push_back({{"mesh", 0}});
  EXPECT_THAT(t.error(), HasSubstr("levels deep"));
  t.doc["nodes"] = json::parse(R"([{"mesh": 3}])");
  EXPECT_THAT(t.error(), HasSubstr("node 0: mesh 3 does not exist (1 meshes)"));
  t.doc["nodes"] = json::parse(R"([{"mesh": 0, "translation": [1, 2]}])");
  EXPECT_THAT(t.error(), HasSubstr("node 0: translation has 2 numbers, need 3"));
  t.doc["nodes"] = json::parse(R"([{"mesh": 0}])");
  t.doc["scene"] = 3;
  EXPECT_THAT(t.error(), HasSubstr("scene 3 (the default scene) does not exist (1 scenes)"));
}

TEST(GltfReader, AccessorAndBufferErrorsNameTheElement) {
  const auto with = [](auto edit) {
    Tetra t;
    edit(t);
    return t.error();
  };
  EXPECT_THAT(
      with([](Tetra& t) { t.doc["accessors"][0]["count"] = 3; }),
      HasSubstr("mesh 0 primitive 0 indices accessor 1: index 5 is 3, past the 3 positions"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["accessors"][0]["count"] = 5; }),
              HasSubstr("POSITION accessor 0: 5 elements of 12 bytes, 12 apart, from byte 0 do not "
                        "fit in bufferView 0 (48 bytes)"));
  EXPECT_THAT(
      with([](Tetra& t) { t.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 7; }),
      HasSubstr("accessor 7 does not exist (2 accessors)"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["accessors"][0]["type"] = "VEC2"; }),
              HasSubstr("accessor 0 is VEC2, need VEC3"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["accessors"][1]["componentType"] = 5126; }),
              HasSubstr("accessor 1 has float components, need unsigned byte"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["bufferViews"][1]["byteLength"] = 100; }),
              HasSubstr("bufferView 1: bytes 48 .. 148 lie outside buffer 0 (72 bytes)"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["accessors"][0]["bufferView"] = 4294967296; }),
              HasSubstr("accessors[0].bufferView = 4294967296: integer out of range"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["bufferViews"][0]["byteOffset"] = -4; }),
              HasSubstr("integer out of range"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["buffers"][0]["uri"] = "tetra.bin"; }),
              HasSubstr("buffer 0 is the external file 'tetra.bin'"));
  EXPECT_THAT(with([](Tetra& t) { t.doc["extensionsRequired"] = {"EXT_meshopt_compression"}; }),
              HasSubstr("requires the extension EXT_meshopt_compression"));
  EXPECT_THAT(with([](Tetra& t) {
                json deep = 1;
                for (int i = 0; i < 100; ++i) deep = json::array({deep});
                t.doc["nodes"][0]["extras"] = deep;
              }),
              HasSubstr("nested deeper than 64 levels"));
  // A float NaN position (bytes patched: JSON has no NaN).
  Tetra t;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  t.bin.replace(16, 4, reinterpret_cast<const char*>(&nan), 4);
  EXPECT_THAT(t.error(), HasSubstr("accessor 0: element 1 has a non-finite coordinate"));
}

TEST(GltfReader, LimitsAreCheckedBeforeReading) {
  Tetra t;
  EXPECT_THROW(t.read({.max_faces = 3}), LimitExceeded);
  EXPECT_THROW(t.read({.max_vertices = 3}), LimitExceeded);
  // POSITION without a buffer view is 10^8 zeros: refused, not allocated.
  t.doc["accessors"][0] = {{"componentType", 5126}, {"count", 100000000}, {"type", "VEC3"}};
  EXPECT_THROW(t.read(), LimitExceeded);
  // 10^5 instances of the mesh from a few hundred kB: the claimed triangles are checked first.
  Tetra many;
  many.doc["scenes"][0]["nodes"] = json::array();
  for (int i = 0; i < 100000; ++i) {
    many.doc["nodes"].push_back({{"mesh", 0}});
    many.doc["scenes"][0]["nodes"].push_back(i + 1);
  }
  EXPECT_THROW(many.read({.max_faces = 1000}), LimitExceeded);
}

TEST(GltfReader, PrimitivesSharingPositionsReadThemOnce) {
  // 20 primitives on one sparse POSITION accessor of 900000 elements (zeros but for the
  // tetrahedron's 4): read once it fits the element budget, read per primitive it would not.
  Tetra t;
  t.bin += std::string("\0\1\2\3", 4);
  t.doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 72}, {"byteLength", 4}});
  t.doc["buffers"][0]["byteLength"] = 76;
  t.doc["accessors"][0] = json::parse(R"({"componentType": 5126, "count": 900000, "type": "VEC3",
    "sparse": {"count": 4, "indices": {"bufferView": 2, "componentType": 5121},
               "values": {"bufferView": 0}}})");
  t.doc["meshes"][0]["primitives"] = json::array();
  for (int i = 0; i < 20; ++i)
    t.doc["meshes"][0]["primitives"].push_back(
        json::parse(R"({"attributes": {"POSITION": 0}, "indices": 1})"));
  DecodeReport r;
  const TriMesh m = t.read({.repair = true}, &r);
  EXPECT_EQ(r.faces_read, 80);
  EXPECT_EQ(m.n_faces(), 4u);  // the copies are exact duplicates
  EXPECT_NEAR(testing::signed_volume(m), 1.0 / 6, 1e-12);
}

TEST(GltfReader, JsonGltfWithDataUrisAndAnExternalImage) {
  Tetra t;
  static const char* b64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string uri = "data:application/octet-stream;base64,";
  for (size_t i = 0; i < t.bin.size(); i += 3) {  // 72 bytes: no padding needed
    const auto b = [&](size_t k) { return static_cast<uint8_t>(t.bin[i + k]); };
    const uint32_t v = b(0) << 16 | b(1) << 8 | b(2);
    for (int s = 18; s >= 0; s -= 6) uri += b64[(v >> s) & 63];
  }
  t.doc["buffers"][0]["uri"] = uri;
  t.doc["images"] = json::parse(R"([{"uri": "texture.png"}])");
  DecodeReport r;
  const TriMesh m = decode_mesh("  \n" + t.doc.dump(), MeshFormat::glb, {}, &r);
  EXPECT_EQ(m.n_faces(), 4u);
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_THAT(r.warnings[0], HasSubstr("image 0 is the external file 'texture.png'; not read"));
}

TEST(GltfWriter, PlainUsesShortIndicesAndDracoAccessorsDescribeTheDecodedMesh) {
  const TriMesh m = testing::uv_sphere(8, 12);
  auto [plain, plain_bin] = split_glb(encode_mesh(m, MeshFormat::glb, {.glb_draco = false}));
  EXPECT_EQ(plain["accessors"][1]["componentType"], 5123);
  EXPECT_EQ(plain["accessors"][0]["count"], m.n_vertices());
  EXPECT_EQ(plain["accessors"][0]["min"].size(), 3u);
  EXPECT_EQ(plain_bin.size(), 12 * m.n_vertices() + 2 * 3 * m.n_faces());
  auto [draco, draco_bin] =
      split_glb(encode_mesh(m, MeshFormat::glb, {.draco_quantization_bits = 11}));
  EXPECT_EQ(draco["extensionsRequired"], json::array({"KHR_draco_mesh_compression"}));
  EXPECT_FALSE(draco["accessors"][0].contains("bufferView"));
  EXPECT_EQ(draco["accessors"][1]["count"], 3 * m.n_faces());
  const auto& ext = draco["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"];
  EXPECT_EQ(ext["bufferView"], 0);
  const auto length = draco["bufferViews"][0]["byteLength"].get<size_t>();
  EXPECT_TRUE(length <= draco_bin.size() && draco_bin.size() < length + 4) << length;
  // The extension's ids are checked when read.
  draco["meshes"][0]["primitives"][0]["extensions"]["KHR_draco_mesh_compression"]["bufferView"] = 3;
  try {
    decode_mesh(make_glb(draco, draco_bin), MeshFormat::glb);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_THAT(
        e.what(),
        HasSubstr("mesh 0 primitive 0: KHR_draco_mesh_compression bufferView 3 does not exist"));
  }
  EXPECT_THROW(write_mesh_file(m, ::testing::TempDir() + "/x.gltf"), InvalidInput);
}

}  // namespace
}  // namespace remesh::io

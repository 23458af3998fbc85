// The glTF corpus (tests/data/gltf, files written by glTF-Transform, draco3dgltf, obj2gltf and
// Blender): every file of expected.json read as the CLI reads it (read_mesh_file with the
// default job's repair on) gives the triangle count and world bounding box that glTF-Transform
// computed, or the refusal. Where the strict build (repair off) accepts the file, the signed
// volume too (it checks the winding of strips, fans and mirrored instances).
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/util/errors.h"
#include "tests/io/io_test_util.h"

namespace remesh::io {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

const fs::path kCorpus = fs::path(REMESH_REAL_DATA) / "gltf";

json read_json(const fs::path& p) {
  std::ifstream in(p);
  return json::parse(in);
}

std::vector<json> corpus_entries() {
  const json expected = read_json(kCorpus / "expected.json");
  return expected.at("files").get<std::vector<json>>();
}

/// A .gltf whose buffers are files beside it: refused (a job is the bytes of one file).
bool has_external_buffers(const fs::path& p) {
  if (p.extension() != ".gltf") return false;
  for (const json& b : read_json(p).value("buffers", json::array()))
    if (b.contains("uri") && b["uri"].get<std::string>().rfind("data:", 0) != 0) return true;
  return false;
}

class GltfCorpus : public ::testing::TestWithParam<json> {};

TEST_P(GltfCorpus, ReadsWhatGltfTransformReads) {
  const json& e = GetParam();
  const fs::path path = kCorpus / e.at("file").get<std::string>();
  const std::string name = path.filename().string();
  const auto expect_refusal = [&](const char* why) {
    try {
      read_mesh_file(path.string(), {.repair = true});
      ADD_FAILURE() << name << " was read; expected a refusal saying " << why;
    } catch (const InvalidInput& ex) {
      EXPECT_NE(std::string(ex.what()).find(why), std::string::npos) << ex.what();
    }
  };
  if (has_external_buffers(path)) return expect_refusal("external file");
  if (e.value("refuse", false)) return expect_refusal("no triangles");
  DecodeReport report;
  const TriMesh m = read_mesh_file(path.string(), {.repair = true}, &report);
  EXPECT_EQ(report.faces_read, e.at("triangles").get<int64_t>()) << name;
  const Eigen::AlignedBox3d box = testing::bbox(m);
  const Vec3 lo(e["bbox_min"][0], e["bbox_min"][1], e["bbox_min"][2]);
  const Vec3 hi(e["bbox_max"][0], e["bbox_max"][1], e["bbox_max"][2]);
  const double tol = 1e-5 * (hi - lo).norm();
  EXPECT_LE((box.min() - lo).cwiseAbs().maxCoeff(), tol)
      << name << " min " << box.min().transpose();
  EXPECT_LE((box.max() - hi).cwiseAbs().maxCoeff(), tol)
      << name << " max " << box.max().transpose();
  const bool skips = e.value("points_lines_primitives", 0) > 0;
  bool warned = false;
  for (const auto& w : report.warnings)
    warned |= w.find("point or line primitives skipped") != std::string::npos;
  EXPECT_EQ(warned, skips) << name;

  // Strictly built (no repair), the triangles keep glTF's winding: the signed volume matches.
  try {
    const TriMesh strict = read_mesh_file(path.string(), {.repair = false});
    const double want = e.at("signed_volume").get<double>();
    EXPECT_NEAR(testing::signed_volume(strict), want,
                1e-5 * (std::abs(want) + std::pow((hi - lo).norm(), 3)))
        << name;
    RecordProperty("signed_volume", "checked");
  } catch (const TopologyError&) {
    // Instances or strips that meet in non-manifold ways: only the repaired mesh exists.
  } catch (const InvalidInput& ex) {
    EXPECT_NE(std::string(ex.what()).find("degenerate"), std::string::npos)
        << name << ": " << ex.what();
  }
}

INSTANTIATE_TEST_SUITE_P(Files, GltfCorpus, ::testing::ValuesIn(corpus_entries()),
                         [](const ::testing::TestParamInfo<json>& info) {
                           std::string n = info.param.at("file").get<std::string>();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

// The Blender exports' texture samplers and embedded images: the assets that crashed while
// libdraco's tinygltf copy and ours shared the tinygltf::Model type.
TEST(GltfCorpusFiles, TexturedAssetsWithSamplersAreRead) {
  for (const char* f : {"textured_cube.glb", "webxr_pico_neo3_left.glb", "embedded.gltf"}) {
    const json gltf_json = [&] {
      if (fs::path(f).extension() == ".gltf") return read_json(kCorpus / f);
      std::ifstream in(kCorpus / f, std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      uint32_t n = 0;
      std::memcpy(&n, bytes.data() + 12, 4);
      return json::parse(bytes.substr(20, n));
    }();
    ASSERT_FALSE(gltf_json.value("samplers", json::array()).empty()) << f;
    ASSERT_FALSE(gltf_json.value("images", json::array()).empty()) << f;
    EXPECT_GT(read_mesh_file((kCorpus / f).string(), {.repair = true}).n_faces(), 0u) << f;
  }
}

}  // namespace
}  // namespace remesh::io

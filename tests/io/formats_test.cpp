// Draco, GLB, PLY, OFF, STL round trips, option checks, file wrappers, and interoperability with
// Debian's draco_encoder / draco_decoder executables.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/io/mesh_io.h"
#include "core/mesh/validate.h"
#include "core/util/errors.h"
#include "tests/io/io_test_util.h"

namespace remesh::io {
namespace {

namespace fs = std::filesystem;
using testing::bbox;

/// p rounded to float32. The volatile is needed: GCC 12's SLP vectorizer at -O2/-O3 drops the
/// double -> float -> double round trip for the two vectorized lanes (wrong code, observed here).
Vec3 as_float(const Vec3& p) {
  Vec3 r;
  for (int k = 0; k < 3; ++k) {
    volatile float f = static_cast<float>(p[k]);
    r[k] = f;
  }
  return r;
}

using Key = std::array<double, 3>;
Key key(const Vec3& p) { return {p[0], p[1], p[2]}; }

/// Checks that b is a re-indexed copy of a whose positions are f(a's positions) exactly:
/// same counts, a bijection by position and the same faces (up to rotation).
::testing::AssertionResult same_mesh_up_to_order(const TriMesh& a, const TriMesh& b,
                                                 Vec3 (*f)(const Vec3&)) {
  if (a.n_vertices() != b.n_vertices() || a.n_faces() != b.n_faces())
    return ::testing::AssertionFailure() << "counts " << a.n_vertices() << "/" << a.n_faces()
                                         << " vs " << b.n_vertices() << "/" << b.n_faces();
  std::map<Key, int> index;
  for (auto v : a.vertices()) index[key(f(a.point(v)))] = v.idx();
  std::set<std::array<int, 3>> faces;
  auto canon = [](std::array<int, 3> t) {
    while (t[0] > t[1] || t[0] > t[2]) t = {t[1], t[2], t[0]};
    return t;
  };
  for (auto fh : a.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : a.fv_range(fh)) t[k++] = v.idx();
    faces.insert(canon(t));
  }
  for (auto fh : b.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : b.fv_range(fh)) {
      auto it = index.find(key(b.point(v)));
      if (it == index.end())
        return ::testing::AssertionFailure()
               << "position of vertex " << v.idx() << " (" << b.point(v).transpose()
               << ") not found";
      t[k++] = it->second;
    }
    if (!faces.count(canon(t))) return ::testing::AssertionFailure() << "face " << fh.idx();
  }
  return ::testing::AssertionSuccess();
}

Vec3 identity(const Vec3& p) { return p; }

TEST(Formats, NamesAndExtensions) {
  EXPECT_EQ(format_from_path("a/b/Mesh.OBJ"), MeshFormat::obj);
  EXPECT_EQ(format_from_path("x.drc"), MeshFormat::draco);
  EXPECT_EQ(format_from_path("x.ply"), MeshFormat::ply);
  EXPECT_EQ(format_from_path("x.Off"), MeshFormat::off);
  EXPECT_EQ(format_from_path("x.stl"), MeshFormat::stl);
  EXPECT_EQ(format_from_path("x.GLB"), MeshFormat::glb);
  EXPECT_EQ(format_from_path("x.gltf"), MeshFormat::glb);  // the glTF reader takes both containers
  EXPECT_THROW(format_from_path("dir.obj/file"), InvalidInput);
  try {
    format_from_path("some/mesh.xyz");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("some/mesh.xyz"), std::string::npos);
  }
  for (auto f : {MeshFormat::obj, MeshFormat::draco, MeshFormat::ply, MeshFormat::off,
                 MeshFormat::stl, MeshFormat::glb})
    EXPECT_EQ(parse_format(format_name(f)), f);
  EXPECT_EQ(parse_format("DRC"), MeshFormat::draco);
  EXPECT_THROW(parse_format("gltf"), InvalidInput);
}

TEST(Draco, LosslessRoundTripIsFloat32Exact) {
  const TriMesh m = testing::noisy_sphere(24, 40);
  for (int level : {0, 7, 10}) {
    const std::string bytes =
        encode_mesh(m, MeshFormat::draco, {.draco_quantization_bits = 0,
                                           .draco_compression_level = level});
    const TriMesh back = decode_mesh(bytes, MeshFormat::draco);
    EXPECT_TRUE(same_mesh_up_to_order(m, back, as_float)) << "level " << level;
  }
}

TEST(Draco, QuantizedRoundTripWithinHalfAStep) {
  const TriMesh m = testing::noisy_sphere(24, 40);
  const auto box = bbox(m);
  const double range = box.sizes().maxCoeff();
  for (int bits : {8, 11, 14, 20}) {
    const TriMesh back = decode_mesh(
        encode_mesh(m, MeshFormat::draco, {.draco_quantization_bits = bits}), MeshFormat::draco);
    ASSERT_EQ(back.n_vertices(), m.n_vertices());
    ASSERT_EQ(back.n_faces(), m.n_faces());
    const double bound = 0.5 * range / ((1 << bits) - 1) * 1.001 + 4e-7 * range;
    double worst = 0;
    for (auto v : back.vertices()) {
      double best = 1e300;
      Vec3 d_best;
      for (auto u : m.vertices()) {
        const Vec3 d = back.point(v) - m.point(u);
        if (d.squaredNorm() < best) best = d.squaredNorm(), d_best = d;
      }
      worst = std::max(worst, d_best.cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, bound) << bits << " bits";
    EXPECT_GT(worst, 0.0) << bits << " bits should lose something";
  }
}

TEST(Draco, ValidatesOptionsNamingTheParameter) {
  const TriMesh m = testing::uv_sphere(4, 6);
  for (int bits : {-1, 31}) try {
      encode_mesh(m, MeshFormat::draco, {.draco_quantization_bits = bits});
      FAIL();
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("draco_quantization_bits"), std::string::npos);
    }
  for (int level : {-1, 11}) try {
      encode_mesh(m, MeshFormat::draco, {.draco_compression_level = level});
      FAIL();
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("draco_compression_level"), std::string::npos);
    }
  // 30 bits is accepted too, but Draco then spends ~1 min on table set-up even for a tiny mesh.
  EXPECT_NO_THROW(encode_mesh(m, MeshFormat::draco, {.draco_quantization_bits = 20}));
}

TEST(Draco, GarbageAndEmptyAreInvalidInputWithDracosMessage) {
  EXPECT_THROW(decode_mesh("", MeshFormat::draco), InvalidInput);
  try {
    decode_mesh("this is not a draco file at all", MeshFormat::draco);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("Not a Draco file"), std::string::npos) << e.what();
  }
  // A truncated real stream.
  const std::string bytes = encode_mesh(testing::uv_sphere(8, 12), MeshFormat::draco);
  EXPECT_THROW(decode_mesh(bytes.substr(0, bytes.size() / 2), MeshFormat::draco), InvalidInput);
  EXPECT_THROW(decode_mesh(bytes, MeshFormat::draco, {.max_vertices = 10}), LimitExceeded);
}

// ---- binary glTF (.glb) ----

TEST(Glb, LosslessRoundTripIsFloat32Exact) {
  const TriMesh m = testing::noisy_sphere(24, 40);
  for (bool draco : {true, false}) {
    const std::string bytes =
        encode_mesh(m, MeshFormat::glb, {.draco_quantization_bits = 0, .glb_draco = draco});
    ASSERT_EQ(bytes.substr(0, 4), "glTF");
    EXPECT_EQ(bytes.find("KHR_draco_mesh_compression") != std::string::npos, draco);
    const TriMesh back = decode_mesh(bytes, MeshFormat::glb);
    EXPECT_TRUE(same_mesh_up_to_order(m, back, as_float)) << "draco " << draco;
  }
}

TEST(Glb, QuantizedIsSmallerAndWithinHalfAStep) {
  const TriMesh m = testing::noisy_sphere(24, 40);
  const double range = bbox(m).sizes().maxCoeff();
  const std::string lossless = encode_mesh(m, MeshFormat::glb);
  const std::string plain = encode_mesh(m, MeshFormat::glb, {.glb_draco = false});
  const std::string q = encode_mesh(m, MeshFormat::glb, {.draco_quantization_bits = 14});
  EXPECT_LT(lossless.size(), plain.size());
  EXPECT_LT(q.size(), lossless.size());
  const TriMesh back = decode_mesh(q, MeshFormat::glb);
  ASSERT_EQ(back.n_vertices(), m.n_vertices());
  ASSERT_EQ(back.n_faces(), m.n_faces());
  const double bound = 0.5 * range / ((1 << 14) - 1) * 1.001 + 4e-7 * range;
  for (auto v : back.vertices()) {
    double best = 1e300;
    for (auto u : m.vertices())
      best = std::min(best, (back.point(v) - m.point(u)).cwiseAbs().maxCoeff());
    ASSERT_LE(best, bound) << "vertex " << v.idx();
  }
}

TEST(Glb, BadInputIsInvalidInputSayingWhat) {
  const auto message = [](const std::string& bytes) {
    try {
      decode_mesh(bytes, MeshFormat::glb);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no InvalidInput");
  };
  EXPECT_NE(message("").find("empty"), std::string::npos) << message("");
  EXPECT_NE(message("glTF").find("too short"), std::string::npos) << message("glTF");
  // JSON is read as a .gltf: without meshes it has no triangles; other bytes are no glTF.
  EXPECT_NE(message("{\"asset\":{\"version\":\"2.0\"}}   ").find("no triangles"), std::string::npos)
      << message("{\"asset\":{\"version\":\"2.0\"}}");
  EXPECT_NE(message("solid ascii stl, not glTF").find("not a binary glTF"), std::string::npos);
  const std::string bytes = encode_mesh(testing::uv_sphere(8, 12), MeshFormat::glb);
  EXPECT_NE(message(bytes.substr(0, bytes.size() / 2)).find("truncated"), std::string::npos);
  std::string v1 = bytes;
  v1[4] = 1;
  EXPECT_NE(message(v1).find("version 1"), std::string::npos) << message(v1);
  // A body of garbage behind a valid header reaches the glTF parser: its message, no crash.
  std::string junk = bytes.substr(0, 12) + std::string(bytes.size() - 12, '\x5a');
  EXPECT_NE(message(junk).find("glTF"), std::string::npos) << message(junk);
  EXPECT_THROW(decode_mesh(bytes, MeshFormat::glb, {.max_vertices = 10}), LimitExceeded);
  // A plain GLB whose POSITION accessor claims 3 points: every larger index is refused before
  // libdraco's decoder, which would read past the positions (ASan, hostile_test mutations).
  const TriMesh m = testing::uv_sphere(8, 12);
  std::string plain = encode_mesh(m, MeshFormat::glb, {.glb_draco = false});
  const std::string count = "\"count\":" + std::to_string(m.n_vertices());
  const size_t at = plain.find(count);
  ASSERT_NE(at, std::string::npos);
  std::string three = "\"count\":3";
  three.resize(count.size(), ' ');  // same length: the chunk sizes stay right
  plain.replace(at, count.size(), three);
  EXPECT_NE(message(plain).find("past the 3 positions"), std::string::npos) << message(plain);
}

// ---- PLY / OFF / STL through OpenMesh ----

struct OmCase {
  MeshFormat format;
  bool binary;
  bool exact_double;  // else float32-exact
};

class OpenMeshFormats : public ::testing::TestWithParam<OmCase> {};

TEST_P(OpenMeshFormats, RoundTrip) {
  const auto c = GetParam();
  const TriMesh m = testing::noisy_sphere(10, 16);
  const std::string bytes = encode_mesh(m, c.format, {.binary = c.binary});
  DecodeReport r;
  const TriMesh back = decode_mesh(bytes, c.format, {}, &r);
  EXPECT_EQ(r.faces_read, static_cast<int64_t>(m.n_faces()));
  if (c.exact_double) {
    EXPECT_TRUE(same_mesh_up_to_order(m, back, identity));
  } else {
    EXPECT_TRUE(same_mesh_up_to_order(m, back, as_float));
  }
  EXPECT_EQ(r.vertices_read, static_cast<int64_t>(m.n_vertices()));
}

INSTANTIATE_TEST_SUITE_P(
    All, OpenMeshFormats,
    ::testing::Values(OmCase{MeshFormat::ply, true, false}, OmCase{MeshFormat::ply, false, false},
                      OmCase{MeshFormat::off, false, false}, OmCase{MeshFormat::stl, true, false},
                      OmCase{MeshFormat::stl, false, false}),
    [](const auto& info) {
      return std::string(format_name(info.param.format)) + (info.param.binary ? "_binary" : "_ascii");
    });

TEST(OpenMeshFormats, StlWeldsSharedCorners) {
  const std::string stl =
      "solid two\n"
      "facet normal 0 0 1\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 1 0\n"
      " endloop\nendfacet\n"
      "facet normal 0 0 1\n outer loop\n  vertex 1 0 0\n  vertex 1 1 0\n  vertex 0 1 0\n"
      " endloop\nendfacet\nendsolid two\n";
  DecodeReport r;
  const TriMesh m = decode_mesh(stl, MeshFormat::stl, {}, &r);
  EXPECT_EQ(m.n_vertices(), 4u);
  EXPECT_EQ(m.n_faces(), 2u);
  EXPECT_EQ(r.vertices_read, 4);
}

TEST(OpenMeshFormats, NonManifoldAndDegenerateAreReportedNotRepaired) {
  const std::string off_nm = "OFF\n5 3 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 0 -1\n"
                             "3 0 1 2\n3 1 0 3\n3 0 1 4\n";
  try {
    decode_mesh(off_nm, MeshFormat::off);
    FAIL();
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("OFF face 2"), std::string::npos) << e.what();
  }
  const std::string off_deg = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 1\n";
  EXPECT_THROW(decode_mesh(off_deg, MeshFormat::off), InvalidInput);
  const std::string off_quad = "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
  DecodeReport r;
  EXPECT_EQ(decode_mesh(off_quad, MeshFormat::off, {}, &r).n_faces(), 2u);
  EXPECT_EQ(r.polygons_triangulated, 1);
  EXPECT_THROW(decode_mesh(off_quad, MeshFormat::off, {.max_faces = 1}), LimitExceeded);
}

TEST(OpenMeshFormats, GarbageIsInvalidInput) {
  for (auto f : {MeshFormat::ply, MeshFormat::off, MeshFormat::stl}) {
    EXPECT_THROW(decode_mesh("", f), InvalidInput) << format_name(f);
    EXPECT_THROW(decode_mesh("garbage garbage garbage\n1 2 3\n", f), InvalidInput)
        << format_name(f);
  }
  EXPECT_THROW(decode_mesh("OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", MeshFormat::off), InvalidInput);
}

// A unit cube as OFF: 8 vertices (each line "x y z" and then `extra`), 6 quads.
std::string off_cube(const std::string& header, const std::string& extra = "") {
  std::string s = header;
  for (int i = 0; i < 8; ++i)
    s += std::to_string(i & 1) + " " + std::to_string((i >> 1) & 1) + " " +
         std::to_string((i >> 2) & 1) + extra + "\n";
  return s + "4 0 2 3 1\n4 4 5 7 6\n4 0 1 5 4\n4 2 6 7 3\n4 0 4 6 2\n4 1 3 7 5\n";
}

TEST(OpenMeshFormats, OffCountsOnTheKeywordsLine) {
  // As other tools write OFF headers: the counts on the keyword's line, also run together with
  // it; COFF / NOFF / STOFF / CNOFF with their extra vertex columns; comments and blank lines.
  struct Case {
    const char* header;
    const char* extra;
  };
  const Case cases[] = {
      {"OFF\n8 6 12\n", ""},
      {"OFF 8 6 12\n", ""},
      {"OFF8 6 12\n", ""},
      {"OFF8 6 12 # vertices faces edges\n", ""},
      {"OFF8 6\n", ""},
      {"OFF\r\n8 6 12\r\n", ""},
      {"# written by a tool\n\nOFF\n# counts follow\n\n8 6 12\n", ""},
      {"\n# comment\nOFF 8 6 0\n", ""},
      {"COFF8 6 12\n", " 0.5 0.5 0.5 1"},
      {"COFF 8 6 12\n", " 255 0 0 255"},
      {"NOFF8 6 12\n", " 0 0 1"},
      {"STOFF 8 6 12\n", " 0.25 0.75"},
      {"CNOFF8 6 12\n", " 0 0 1 1 0 0 1"},
  };
  const TriMesh ref = decode_mesh(off_cube("OFF\n8 6 12\n"), MeshFormat::off);
  for (const Case& c : cases) {
    SCOPED_TRACE(c.header);
    DecodeReport r;
    // With the defaults of remesh-client's jobs (repair on), as `remesh-client run x.off` reads.
    const TriMesh m = decode_mesh(off_cube(c.header, c.extra), MeshFormat::off, {.repair = true}, &r);
    EXPECT_EQ(m.n_vertices(), 8u);
    EXPECT_EQ(m.n_faces(), 12u);
    EXPECT_EQ(r.polygons_triangulated, 6);
    EXPECT_EQ(r.repair.actions(), 0);
    EXPECT_TRUE(validate(m).closed);
    for (auto v : m.vertices()) EXPECT_EQ(m.point(v), ref.point(v)) << v.idx();
  }
  const auto message = [](const std::string& bytes) {
    try {
      decode_mesh(bytes, MeshFormat::off, {.repair = true});
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(off_cube("OFFX 8 6 12\n")).find("line 1: unknown OFF keyword 'OFFX'"),
            std::string::npos);
  EXPECT_NE(message(off_cube("4OFF8 6 12\n")).find("only 3-dimensional"), std::string::npos);
  EXPECT_NE(message(off_cube("OFF8\n")).find("got 1 number(s)"), std::string::npos);
  EXPECT_NE(message(off_cube("OFF8 x 12\n")).find("face count 'x'"), std::string::npos);
  EXPECT_NE(message(off_cube("OFF9 6 12\n")).find("input ends"), std::string::npos);
  // Lines after such a header keep their numbers.
  std::string bad = off_cube("# c\nOFF8 6 12\n");
  bad.replace(bad.find("1 1 0"), 5, "1 y 0");
  EXPECT_NE(message(bad).find("OFF line 6: vertex 3: bad number 'y'"), std::string::npos)
      << message(bad);
}

// ---- files and external tools ----

class TempDir {
 public:
  TempDir() {
    path_ = fs::temp_directory_path() /
            ("remesh_io_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
  static inline int counter_ = 0;
};

TEST(Files, WriteReadAndErrorsNameThePath) {
  TempDir dir;
  const TriMesh m = testing::noisy_sphere(6, 8);
  for (const char* name : {"a.obj", "a.drc", "a.ply", "a.off", "a.stl"}) {
    write_mesh_file(m, dir / name);
    EXPECT_EQ(read_mesh_file(dir / name).n_faces(), m.n_faces()) << name;
  }
  const std::string missing = dir / "missing.obj";
  try {
    read_mesh_file(missing);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
  }
  const std::string bad = dir / "bad.obj";
  std::ofstream(bad) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n";
  try {
    read_mesh_file(bad);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(bad + ": OBJ line 4:"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_mesh_file(m, dir / "x.unknown"), InvalidInput);
  EXPECT_THROW(write_mesh_file(m, dir / "no/such/dir/x.obj"), InvalidInput);
}

bool have_tool(const char* name) {
  return std::system(("command -v " + std::string(name) + " > /dev/null 2>&1").c_str()) == 0;
}

TEST(DracoTools, OurObjThroughDracoEncoderDecodesWithUs) {
  if (!have_tool("draco_encoder")) GTEST_SKIP() << "draco_encoder not installed";
  TempDir dir;
  const TriMesh m = testing::noisy_sphere(16, 24);
  write_mesh_file(m, dir / "in.obj");
  const std::string cmd = "draco_encoder -i " + (dir / "in.obj") + " -o " + (dir / "out.drc") +
                          " -qp 0 -cl 7 > " + (dir / "log.txt") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const TriMesh back = read_mesh_file(dir / "out.drc");
  EXPECT_TRUE(same_mesh_up_to_order(m, back, as_float));
  // -point_cloud gives a Draco point cloud, which we refuse clearly.
  const std::string pc = "draco_encoder -point_cloud -i " + (dir / "in.obj") + " -o " +
                         (dir / "pc.drc") + " > " + (dir / "log.txt") + " 2>&1";
  ASSERT_EQ(std::system(pc.c_str()), 0) << pc;
  try {
    read_mesh_file(dir / "pc.drc");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("Draco point cloud, not a triangle mesh"),
              std::string::npos);
  }
}

TEST(DracoTools, OurDracoDecodesWithDracoDecoder) {
  if (!have_tool("draco_decoder")) GTEST_SKIP() << "draco_decoder not installed";
  TempDir dir;
  const TriMesh m = testing::noisy_sphere(16, 24);
  write_mesh_file(m, dir / "ours.drc", {.draco_quantization_bits = 0});
  const std::string cmd = "draco_decoder -i " + (dir / "ours.drc") + " -o " +
                          (dir / "back.obj") + " > " + (dir / "log.txt") + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const TriMesh back = read_mesh_file(dir / "back.obj");
  ASSERT_EQ(back.n_vertices(), m.n_vertices());
  ASSERT_EQ(back.n_faces(), m.n_faces());
  // draco_decoder prints floats in decimal; the positions agree to float precision.
  std::vector<Vec3> ours;
  for (auto v : m.vertices()) ours.push_back(as_float(m.point(v)));
  for (auto v : back.vertices()) {
    double best = 1e300;
    for (const auto& p : ours) best = std::min(best, (back.point(v) - p).cwiseAbs().maxCoeff());
    ASSERT_LE(best, 1e-6) << v.idx();
  }
}

}  // namespace
}  // namespace remesh::io

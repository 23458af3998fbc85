// Per-vertex attributes (colours, UVs, normals) through the OBJ and PLY readers and writers,
// and the formats that keep positions only.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/mesh/attributes.h"
#include "core/util/errors.h"
#include "tests/io/io_test_util.h"

namespace remesh::io {
namespace {

namespace fs = std::filesystem;

/// A sphere with every attribute: 8-bit colours (eight_bit) or arbitrary floats, alpha (when
/// with_alpha) and random-bit UVs and normals.
TriMesh attributed_sphere(bool eight_bit, bool with_alpha, bool color = true, bool uv = true,
                          bool normal = true) {
  TriMesh m = testing::uv_sphere(6, 8);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::uniform_int_distribution<int> byte(0, 255);
  VertexFields f;
  f.color = color;
  f.uv = uv;
  f.normal = normal;
  f.values.resize(m.n_vertices() * static_cast<size_t>(f.channels()));
  for (size_t v = 0; v < m.n_vertices(); ++v) {
    double* r = f.row(v);
    if (color) {
      for (int c = 0; c < 4; ++c) {
        const float x = eight_bit ? static_cast<float>(byte(rng)) / 255.0f
                                  : static_cast<float>(u(rng)) * 0.7f + 0.5f;
        *r++ = (c == 3 && !with_alpha) ? 1.0 : x;
      }
    }
    if (uv)
      for (int c = 0; c < 2; ++c) *r++ = u(rng);
    if (normal)
      for (int c = 0; c < 3; ++c) *r++ = u(rng);
  }
  set_vertex_fields(m, f);
  return m;
}

/// Same number of vertices, same positions (as float32 when float_positions) and
/// bit-identical attributes.
::testing::AssertionResult same_fields(const TriMesh& a, const TriMesh& b, bool float_positions) {
  if (a.n_vertices() != b.n_vertices()) return ::testing::AssertionFailure() << "vertex count";
  const VertexFields fa = vertex_fields(a), fb = vertex_fields(b);
  if (fa.color != fb.color || fa.uv != fb.uv || fa.normal != fb.normal)
    return ::testing::AssertionFailure() << "attribute set: color " << fa.color << "/" << fb.color
                                         << " uv " << fa.uv << "/" << fb.uv << " normal "
                                         << fa.normal << "/" << fb.normal;
  for (auto v : a.vertices()) {
    Vec3 p = a.point(v);
    if (float_positions)
      for (int k = 0; k < 3; ++k) {
        volatile float x = static_cast<float>(p[k]);  // see formats_test's as_float
        p[k] = x;
      }
    if (p != b.point(v)) return ::testing::AssertionFailure() << "position of vertex " << v.idx();
  }
  for (size_t i = 0; i < fa.values.size(); ++i)
    if (std::memcmp(&fa.values[i], &fb.values[i], sizeof(double)) != 0)
      return ::testing::AssertionFailure() << "value " << i << ": " << fa.values[i] << " vs "
                                           << fb.values[i];
  return ::testing::AssertionSuccess();
}

/// The message of the InvalidInput that decoding `bytes` throws.
std::string refusal(const std::string& bytes, MeshFormat format) {
  try {
    decode_mesh(bytes, format);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "(no InvalidInput)";
}

/// Each input (format, bytes) is refused with a message that contains its text.
struct Refused {
  std::string bytes;
  const char* message;
};
void expect_refused(MeshFormat format, const std::vector<Refused>& cases) {
  for (const Refused& c : cases)
    EXPECT_NE(refusal(c.bytes, format).find(c.message), std::string::npos)
        << refusal(c.bytes, format) << "\n(expected: " << c.message << ")";
}

// ---- OBJ ------------------------------------------------------------------------------------

TEST(AttributesObj, ReadsColoursUvsAndNormals) {
  const std::string obj =
      "v 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 0.25 0.5 0.75 0.5\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1 0\n"
      "vn 0 0 1\nvn 0 0.5 1\n"
      "f 1/1/1 2/2/1 3/3/2\nf 2/2/1 4/4/2 3/3/2\n";
  DecodeReport r;
  const TriMesh m = decode_mesh(obj, MeshFormat::obj, {}, &r);
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_TRUE(m.has_vertex_colors() && m.has_vertex_texcoords2D() && m.has_vertex_normals());
  const auto v = [](int i) { return VertexHandle(i); };
  EXPECT_EQ(m.color(v(0)), OpenMesh::Vec4f(1, 0, 0, 1));
  EXPECT_EQ(m.color(v(3)), OpenMesh::Vec4f(0.25f, 0.5f, 0.75f, 0.5f));
  EXPECT_EQ(m.texcoord2D(v(1)), Eigen::Vector2d(1, 0));
  EXPECT_EQ(m.texcoord2D(v(3)), Eigen::Vector2d(1, 1));
  EXPECT_EQ(m.normal(v(0)), Vec3(0, 0, 1));
  EXPECT_EQ(m.normal(v(2)), Vec3(0, 0.5, 1));
}

TEST(AttributesObj, PlainObjHasNoAttributesAndTheWeightIsNoColour) {
  const TriMesh m = decode_mesh("v 0 0 0 1\nv 1 0 0 1\nv 0 1 0 1\nf 1 2 3\n", MeshFormat::obj);
  EXPECT_FALSE(has_vertex_fields(m));
}

TEST(AttributesObj, UvSeamIsReadAsCornerUvs) {
  // Vertex 2 and 3 are used with vt 2 / vt 5 and vt 3 / vt 6 (different values): a seam. The
  // normals are shared per vertex (vn indices differ at vertex 1 but the values are equal).
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvt 1 1\nvt 0.5 0\nvt 0 0.5\n"
      "vn 0 0 1\nvn 0 0 1\n"
      "f 1/1/1 2/2/1 3/3/1\nf 2/5/2 4/4/2 3/6/2\n";
  DecodeReport r;
  const TriMesh m = decode_mesh(obj, MeshFormat::obj, {}, &r);
  EXPECT_TRUE(r.warnings.empty());
  EXPECT_FALSE(m.has_vertex_texcoords2D());
  EXPECT_TRUE(m.has_vertex_normals());
  ASSERT_TRUE(has_corner_uvs(m));
  const auto uv = corner_uvs(m);
  ASSERT_EQ(uv.size(), 2u);
  using V = Eigen::Vector2d;
  EXPECT_EQ(uv[0], (std::array<V, 3>{V(0, 0), V(1, 0), V(0, 1)}));
  EXPECT_EQ(uv[1], (std::array<V, 3>{V(0.5, 0), V(1, 1), V(0, 0.5)}));
  EXPECT_EQ(material_library(m), nullptr);
  EXPECT_FALSE(has_face_groups(m));
}

TEST(AttributesObj, NormalCreaseAndMissingCornersDropWithWarnings) {
  const std::string obj =
      "v 0 0 0 1 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvn 0 0 1\nvn 1 0 0\n"
      "f 1/1/1 2/1/1 3//1\nf 2//2 4//2 3//2\n";
  DecodeReport r;
  const TriMesh m = decode_mesh(obj, MeshFormat::obj, {}, &r);
  EXPECT_FALSE(has_vertex_fields(m));
  ASSERT_EQ(r.warnings.size(), 3u);
  EXPECT_NE(r.warnings[0].find("3 of 4 vertices have no colour"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[1].find("4 of 6 face corners have no texture coordinate"), std::string::npos)
      << r.warnings[1];
  EXPECT_NE(r.warnings[2].find("normal creases"), std::string::npos) << r.warnings[2];
}

TEST(AttributesObj, BadTexcoordAndNormalIndicesNameTheLine) {
  const std::string head = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvn 0 0 1\n";
  expect_refused(
      MeshFormat::obj,
      {{head + "f 1/1 2/2 3/1\n", "OBJ line 6: texture coordinate index 2 out of range"},
       {head + "f 1/0 2/1 3/1\n", "OBJ line 6: texture coordinate index 0"},
       {head + "f 1//1 2//-2 3//1\n", "OBJ line 6: relative normal index -2 out of range"},
       {head + "\nf 1//1 2//1 3//7\n", "OBJ line 7: normal index 7 out of range"},
       {head + "vt nan 0\nf 1 2 3\n", "OBJ line 6: non-finite texture coordinate"},
       {"v 0 0 0 inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "OBJ line 1: non-finite colour"}});
}

TEST(AttributesObj, RoundTripIsBitExact) {
  for (int mask = 1; mask < 8; ++mask) {
    const TriMesh m = attributed_sphere(false, false, mask & 1, mask & 2, mask & 4);
    const std::string obj = encode_mesh(m, MeshFormat::obj);
    DecodeReport r;
    const TriMesh back = decode_mesh(obj, MeshFormat::obj, {}, &r);
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
    EXPECT_TRUE(same_fields(m, back, false)) << "mask " << mask;
  }
  // Alpha is not written: it reads back as 1.
  const TriMesh a = attributed_sphere(true, true, true, false, false);
  const TriMesh back = decode_mesh(encode_mesh(a, MeshFormat::obj), MeshFormat::obj);
  for (auto v : a.vertices()) {
    auto c = a.color(v);
    c[3] = 1;
    EXPECT_EQ(back.color(v), c);
  }
}

// ---- PLY ------------------------------------------------------------------------------------

TEST(AttributesPly, RoundTripIsBitExactAsciiAndBinary) {
  for (bool binary : {false, true})
    for (bool eight_bit : {false, true})
      for (bool alpha : {false, true}) {
        const TriMesh m = attributed_sphere(eight_bit, alpha);
        const std::string ply = encode_mesh(m, MeshFormat::ply, {.binary = binary});
        const std::string header = ply.substr(0, ply.find("end_header"));
        EXPECT_EQ(header.find(eight_bit ? "property uchar red" : "property float red") !=
                      std::string::npos, true) << header;
        EXPECT_EQ(header.find("alpha") != std::string::npos, alpha) << header;
        DecodeReport r;
        const TriMesh back = decode_mesh(ply, MeshFormat::ply, {}, &r);
        EXPECT_TRUE(r.warnings.empty());
        EXPECT_TRUE(same_fields(m, back, true))
            << "binary " << binary << " 8-bit " << eight_bit << " alpha " << alpha;
      }
}

TEST(AttributesPly, ReadsUcharColoursWithAlphaAsciiAndBinary) {
  const std::string head =
      "ply\nformat FORMAT 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "property uchar alpha\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "property float s\nproperty float t\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const std::string ascii_head = std::string(head).replace(head.find("FORMAT"), 6, "ascii");
  const std::string ascii = ascii_head +
                            "0 0 0 255 0 0 255 0 0 1 0 0\n1 0 0 0 128 0 64 0 0 1 1 0\n"
                            "0 1 0 0 0 1 0 0 0 1 0 1\n3 0 1 2\n";
  std::string binary =
      std::string(head).replace(head.find("FORMAT"), 6, "binary_little_endian");
  const auto add_f = [&](float x) { binary.append(reinterpret_cast<const char*>(&x), 4); };
  const unsigned char rgba[3][4] = {{255, 0, 0, 255}, {0, 128, 0, 64}, {0, 0, 1, 0}};
  const float xyz[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  const float st[3][2] = {{0, 0}, {1, 0}, {0, 1}};
  for (int i = 0; i < 3; ++i) {
    for (float x : xyz[i]) add_f(x);
    binary.append(reinterpret_cast<const char*>(rgba[i]), 4);
    for (float x : {0.f, 0.f, 1.f}) add_f(x);
    for (float x : st[i]) add_f(x);
  }
  binary += '\3';
  for (int32_t i : {0, 1, 2}) binary.append(reinterpret_cast<const char*>(&i), 4);
  for (const std::string* s : {&ascii, static_cast<const std::string*>(&binary)}) {
    const TriMesh m = decode_mesh(*s, MeshFormat::ply);
    ASSERT_TRUE(m.has_vertex_colors() && m.has_vertex_texcoords2D() && m.has_vertex_normals());
    EXPECT_EQ(m.color(VertexHandle(0)), OpenMesh::Vec4f(1, 0, 0, 1));
    EXPECT_EQ(m.color(VertexHandle(1)), OpenMesh::Vec4f(0, 128 / 255.f, 0, 64 / 255.f));
    EXPECT_EQ(m.color(VertexHandle(2)), OpenMesh::Vec4f(0, 0, 1 / 255.f, 0));
    EXPECT_TRUE(colors_are_8bit(vertex_fields(m)));
    EXPECT_EQ(m.texcoord2D(VertexHandle(1)), Eigen::Vector2d(1, 0));
    EXPECT_EQ(m.normal(VertexHandle(2)), Vec3(0, 0, 1));
    // Written again: uchar channels with alpha, the same values.
    const std::string out = encode_mesh(m, MeshFormat::ply, {.binary = false});
    EXPECT_NE(out.find("property uchar alpha"), std::string::npos);
    EXPECT_NE(out.find("\n1 0 0 0 128 0 64 "), std::string::npos) << out;
    EXPECT_TRUE(same_fields(m, decode_mesh(out, MeshFormat::ply), false));
  }
}

std::string ply_triangle(const std::string& vertex_props, const std::string& rows,
                         const std::string& face_props = "") {
  return "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\n"
         "property double z\n" + vertex_props + "element face 1\n"
         "property list uchar int vertex_indices\n" + face_props + "end_header\n" + rows;
}

TEST(AttributesPly, FloatColoursAndOtherNamesAreRead) {
  // Float colours outside [0, 1] are kept as they are; diffuse_* and texture_u/v names.
  const TriMesh m = decode_mesh(
      ply_triangle("property double diffuse_red\nproperty float diffuse_green\n"
                   "property float diffuse_blue\nproperty double texture_u\n"
                   "property double texture_v\n",
                   "0 0 0 0.1 1.5 -0.25 0.125 0.3\n1 0 0 0 0 0 1 0\n0 1 0 1 1 1 0 1\n3 0 1 2\n"),
      MeshFormat::ply);
  ASSERT_TRUE(m.has_vertex_colors() && m.has_vertex_texcoords2D());
  EXPECT_FALSE(m.has_vertex_normals());
  EXPECT_EQ(m.color(VertexHandle(0)), OpenMesh::Vec4f(0.1f, 1.5f, -0.25f, 1));
  EXPECT_EQ(m.texcoord2D(VertexHandle(0)), Eigen::Vector2d(0.125, 0.3));
  // ushort colours are c / 65535.
  const TriMesh w = decode_mesh(
      ply_triangle("property ushort red\nproperty ushort green\nproperty ushort blue\n",
                   "0 0 0 65535 0 0\n1 0 0 0 65535 0\n0 1 0 0 0 65535\n3 0 1 2\n"),
      MeshFormat::ply);
  EXPECT_EQ(w.color(VertexHandle(1)), OpenMesh::Vec4f(0, 1, 0, 1));
}

TEST(AttributesPly, PartialGroupsAndFaceTexcoordsWarn) {
  DecodeReport r;
  const TriMesh m = decode_mesh(
      ply_triangle("property uchar red\nproperty float nx\nproperty float ny\nproperty float nz\n",
                   "0 0 0 1 0 0 1\n1 0 0 2 0 0 1\n0 1 0 3 0 0 1\n3 0 1 2 6 0 0 1 0 0 1\n",
                   "property list uchar float texcoord\n"),
      MeshFormat::ply, {}, &r);
  EXPECT_FALSE(m.has_vertex_colors());
  EXPECT_TRUE(m.has_vertex_normals());
  ASSERT_EQ(r.warnings.size(), 2u);
  EXPECT_NE(r.warnings[0].find("only some of the colour"), std::string::npos) << r.warnings[0];
  EXPECT_NE(r.warnings[1].find("face texcoord lists"), std::string::npos) << r.warnings[1];
}

TEST(AttributesPly, HostileAttributesAreRefused) {
  const std::string rgb = "property float red\nproperty float green\nproperty float blue\n";
  expect_refused(
      MeshFormat::ply,
      {// A colour property of a list type.
       {ply_triangle("property list uchar uchar red\nproperty uchar green\nproperty uchar blue\n",
                     "0 0 0 1 5 0 0\n1 0 0 1 5 0 0\n0 1 0 1 5 0 0\n3 0 1 2\n"),
        "vertex property 'red' is a list"},
       // NaN / inf colours name the vertex; so do a colour beyond float and a non-finite normal.
       {ply_triangle(rgb, "0 0 0 0 0 0\n1 0 0 nan 0 0\n0 1 0 0 0 0\n3 0 1 2\n"),
        "PLY vertex 1: non-finite value of 'red'"},
       {ply_triangle(rgb, "0 0 0 0 0 0\n1 0 0 0 0 0\n0 1 0 0 0 -inf\n3 0 1 2\n"),
        "PLY vertex 2: non-finite value of 'blue'"},
       {ply_triangle("property double red\nproperty double green\nproperty double blue\n",
                     "0 0 0 1e300 0 0\n1 0 0 0 0 0\n0 1 0 0 0 0\n3 0 1 2\n"),
        "PLY vertex 0: non-finite value of 'red'"},
       {ply_triangle("property float nx\nproperty float ny\nproperty float nz\n",
                     "0 0 0 0 0 1\n1 0 0 0 inf 1\n0 1 0 0 0 1\n3 0 1 2\n"),
        "PLY vertex 1: non-finite value of 'ny'"}});
}

TEST(AttributesPly, RepairWeldsAndKeepsEachPositionsColour) {
  // Two triangles sharing an edge, the shared points written twice (vertices 3 and 4 repeat
  // 1 and 2 with the same colours): repair welds them, the colours follow the positions.
  const std::string ply =
      "ply\nformat ascii 1.0\nelement vertex 5\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face 2\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 10 0 0\n1 0 0 20 0 0\n0 1 0 30 0 0\n1 0 0 20 0 0\n0 1 0 30 0 0\n"
      "3 0 1 2\n3 3 4 5\n";
  // One more vertex for the second triangle's third corner.
  std::string with_fourth = ply;
  with_fourth.replace(with_fourth.find("vertex 5"), 8, "vertex 6");
  with_fourth.insert(with_fourth.find("3 0 1 2"), "1 1 0 40 0 0\n");
  with_fourth.replace(with_fourth.find("3 3 4 5"), 7, "3 3 5 4");
  DecodeReport r;
  const TriMesh m = decode_mesh(with_fourth, MeshFormat::ply, {.repair = true}, &r);
  EXPECT_EQ(m.n_vertices(), 4u);
  ASSERT_TRUE(m.has_vertex_colors());
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    const float red = p == Vec3(0, 0, 0) ? 10 : p == Vec3(1, 0, 0) ? 20 : p == Vec3(0, 1, 0) ? 30 : 40;
    EXPECT_EQ(m.color(v), OpenMesh::Vec4f(red / 255.f, 0, 0, 1)) << p.transpose();
  }
}

TEST(AttributesPly, ObjRepairKeepsUvsOnPositions) {
  // An OBJ with an unreferenced vertex, which repair removes (renumbering the others).
  const std::string obj =
      "v 5 5 5 0.5 0.5 0.5\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nf 2 3 4\n";
  const TriMesh m = decode_mesh(obj, MeshFormat::obj, {.repair = true});
  ASSERT_EQ(m.n_vertices(), 3u);
  ASSERT_TRUE(m.has_vertex_colors());
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    const OpenMesh::Vec4f c(p == Vec3(0, 0, 0), p == Vec3(1, 0, 0), p == Vec3(0, 1, 0), 1);
    EXPECT_EQ(m.color(v), c) << p.transpose();
  }
}

// ---- positions-only formats -----------------------------------------------------------------

// Draco, Draco-compressed GLB, OFF and STL (a plain GLB writes them: gltf_materials_test).
// Draco, OFF, STL keep positions only; a Draco GLB is asked for but, the mesh having attributes,
// a plain one is written.
TEST(AttributesOtherFormats, EncodeIgnoresAttributesAndDecodersAddNone) {
  const TriMesh m = attributed_sphere(true, true);
  for (MeshFormat f : {MeshFormat::draco, MeshFormat::glb, MeshFormat::off, MeshFormat::stl}) {
    for (bool glb_draco : {false, true}) {
      if (f != MeshFormat::glb && glb_draco) continue;
      if (f == MeshFormat::glb && !glb_draco) continue;  // plain GLB: gltf_materials_test
      std::string bytes;
      ASSERT_NO_THROW(bytes = encode_mesh(m, f, {.glb_draco = glb_draco})) << format_name(f);
      const TriMesh back = decode_mesh(bytes, f);
      if (f == MeshFormat::glb) {  // Draco asked for: written plain, so nothing is lost
        EXPECT_TRUE(has_vertex_fields(back));
        EXPECT_EQ(bytes.find("KHR_draco_mesh_compression"), std::string::npos);
      } else {
        EXPECT_FALSE(has_vertex_fields(back)) << format_name(f);
      }
      EXPECT_EQ(back.n_faces(), m.n_faces()) << format_name(f);
    }
  }
  // An OFF of a plain mesh is what it was.
  TriMesh plain = m;
  drop_vertex_fields(plain);
  EXPECT_EQ(encode_mesh(m, MeshFormat::off), encode_mesh(plain, MeshFormat::off));
  EXPECT_EQ(encode_mesh(m, MeshFormat::stl), encode_mesh(plain, MeshFormat::stl));
}

// ---- a PLY written by another tool ----------------------------------------------------------

// tests/data/draco-colored-cube.ply: written by Debian's draco_decoder (see tests/data/README.md).
TEST(AttributesPly, ReadsAPlyWrittenByDracoDecoder) {
  std::ifstream in(std::string(REMESH_REAL_DATA) + "/draco-colored-cube.ply", std::ios::binary);
  ASSERT_TRUE(in);
  std::stringstream ss;
  ss << in.rdbuf();
  DecodeReport r;
  const TriMesh m = decode_mesh(ss.str(), MeshFormat::ply, {}, &r);
  EXPECT_TRUE(r.warnings.empty());
  ASSERT_TRUE(m.has_vertex_colors());
  EXPECT_TRUE(colors_are_8bit(vertex_fields(m)));
  // The cube's colours were (x, y, z) * 255 at its corners.
  for (auto v : m.vertices()) {
    const Vec3 p = m.point(v);
    const auto c = m.color(v);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(c[k], static_cast<float>(p[k] > 0.5 ? 255 : 0) / 255.f);
  }
}

// Our binary PLY with 8-bit colours and alpha through Debian's draco_encoder (its own PLY
// reader) and draco_decoder (its own PLY writer): the colours come back on the same positions.
TEST(AttributesPly, OurPlyThroughDracoToolsKeepsTheColours) {
  if (std::system("command -v draco_encoder > /dev/null 2>&1 && "
                  "command -v draco_decoder > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "draco_encoder / draco_decoder not installed";
  const fs::path dir = fs::temp_directory_path() /
                       ("remesh_attr_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                        "_" + std::to_string(std::rand()));
  fs::create_directories(dir);
  const TriMesh m = attributed_sphere(true, true, true, false, false);
  write_mesh_file(m, (dir / "ours.ply").string());
  const std::string cmd = "draco_encoder -i " + (dir / "ours.ply").string() + " -o " +
                          (dir / "x.drc").string() + " -qp 0 -cl 0 > /dev/null 2>&1 && draco_decoder -i " +
                          (dir / "x.drc").string() + " -o " + (dir / "back.ply").string() +
                          " > /dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  const TriMesh back = read_mesh_file((dir / "back.ply").string());
  fs::remove_all(dir);
  ASSERT_TRUE(back.has_vertex_colors());
  ASSERT_EQ(back.n_vertices(), m.n_vertices());
  // Each of our vertices (positions as float32, as the PLY holds them) has its colour there.
  for (auto v : m.vertices()) {
    Vec3 p;
    for (int k = 0; k < 3; ++k) {
      volatile float x = static_cast<float>(m.point(v)[k]);  // see formats_test's as_float
      p[k] = x;
    }
    int found = 0;
    for (auto w : back.vertices())
      if (back.point(w) == p) {
        ++found;
        EXPECT_EQ(back.color(w), m.color(v)) << "vertex " << v.idx();
      }
    EXPECT_EQ(found, 1) << "vertex " << v.idx() << " at " << p.transpose();
  }
}

}  // namespace
}  // namespace remesh::io

// OBJ reader/writer: accepted syntax, exact round trip, limits and a table of malformed inputs.
#include <gtest/gtest.h>

#include <string>

#include "core/io/mesh_io.h"
#include "core/mesh/validate.h"
#include "core/util/errors.h"
#include "tests/io/io_test_util.h"

namespace remesh::io {
namespace {

TriMesh read_obj(const std::string& s, DecodeReport* r = nullptr, const DecodeOptions& o = {}) {
  return decode_mesh(s, MeshFormat::obj, o, r);
}

const char* kQuadPair =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
    "f 1 2 3 4\nf 2 5 6 3\n";

TEST(ObjReader, ReadsAllFaceIndexForms) {
  const std::string s =
      "# header\nmtllib a.mtl\no thing\ng group\ns 1\nusemtl red\n"
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nv 0.5 0.5 1e0\n"
      "vt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\nvp 0.5\n"
      "f 1 2 3\n"
      "f 2/2 4/1 3/3\n"
      "f 1//1 5//1 2//1   # trailing comment\n"
      "f -4/1/1 -1/2/1 -2/3/1\n"  // 2 5 4
      "l 1 2\n";
  DecodeReport r;
  TriMesh m = read_obj(s, &r);
  EXPECT_EQ(m.n_vertices(), 5u);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_EQ(r.faces_read, 4);
  EXPECT_EQ(r.polygons_triangulated, 0);
  EXPECT_EQ(m.point(VertexHandle(4)), Vec3(0.5, 0.5, 1.0));
}

TEST(ObjReader, TriangulatesPolygonsAndCountsThem) {
  DecodeReport r;
  TriMesh m = read_obj(kQuadPair, &r);
  EXPECT_EQ(m.n_faces(), 4u);
  EXPECT_EQ(r.polygons_triangulated, 2);
  EXPECT_EQ(r.faces_read, 4);
  EXPECT_EQ(r.isolated_vertices, 0);
}

TEST(ObjReader, AcceptsCrlfTabsPlusSignAndNoFinalNewline) {
  TriMesh m = read_obj("v +1 0 0\r\nv\t0 1 0\r\nv 0 0 -1.5E-3 1.0\r\n\r\nf 1 2 3");
  ASSERT_EQ(m.n_faces(), 1u);
  EXPECT_EQ(m.point(VertexHandle(0)), Vec3(1, 0, 0));
  EXPECT_EQ(m.point(VertexHandle(2)), Vec3(0, 0, -1.5e-3));
}

TEST(ObjReader, JoinsStatementsContinuedWithABackslash) {
  // Long statements wrapped as other tools write them: `\` at the end of a line (also before
  // CRLF, and with spaces after it) continues the statement on the next line.
  const std::string wrapped =
      "g part \\\n  second_name\n"
      "v 0 0 0\nv 1 0 \\\n0\nv 1 1 0\r\nv 0 \\\r\n1 0\r\nv 2 0 0\nv 2 1 0\n"
      "vt 0 \\\n0\n"
      "f 1 2 \\\n  3 \\ \t\n  4\n"
      "f 2/1 5/1 \\\r\n 6/1 3/1\n"
      "l 1 \\\n 2 \\\n 5\n";
  const std::string plain =
      "g part second_name\n"
      "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\nvt 0 0\n"
      "f 1 2 3 4\nf 2/1 5/1 6/1 3/1\nl 1 2 5\n";
  DecodeReport r, rp;
  const TriMesh m = read_obj(wrapped, &r), p = read_obj(plain, &rp);
  ASSERT_EQ(m.n_vertices(), 6u);
  ASSERT_EQ(m.n_faces(), 4u);
  EXPECT_EQ(r.polygons_triangulated, 2);
  for (auto v : m.vertices()) EXPECT_EQ(m.point(v), p.point(v)) << v.idx();
  EXPECT_EQ(encode_mesh(m, MeshFormat::obj), encode_mesh(p, MeshFormat::obj));
  EXPECT_EQ(r.feature_edges, rp.feature_edges);
  EXPECT_EQ(r.feature_edges.size(), 2u);
  // A backslash at the end of a comment is part of the comment: the next line is a statement.
  EXPECT_EQ(read_obj("# exported from C:\\models\\\n" + plain).n_faces(), 4u);
  // The last line may end with one.
  EXPECT_EQ(read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3 \\").n_faces(), 1u);
}

TEST(ObjReader, KeepsUnreferencedVerticesAndReportsThem) {
  DecodeReport r;
  TriMesh m = read_obj("v 0 0 0\nv 1 0 0\nv 0 1 0\nv 9 9 9\nf 1 2 3\n", &r);
  EXPECT_EQ(m.n_vertices(), 4u);
  EXPECT_EQ(r.isolated_vertices, 1);
}

TEST(ObjReader, LimitsAreHonoured) {
  EXPECT_THROW(read_obj(kQuadPair, nullptr, {.max_vertices = 5}), LimitExceeded);
  EXPECT_THROW(read_obj(kQuadPair, nullptr, {.max_faces = 3}), LimitExceeded);  // 4 after fan
  EXPECT_THROW(read_obj(kQuadPair, nullptr, {.max_faces = 1}), LimitExceeded);
  EXPECT_NO_THROW(read_obj(kQuadPair, nullptr, {.max_vertices = 6, .max_faces = 4}));
  try {
    read_obj(kQuadPair, nullptr, {.max_vertices = 5});
  } catch (const LimitExceeded& e) {
    EXPECT_NE(std::string(e.what()).find("max_vertices"), std::string::npos) << e.what();
  }
}

TEST(ObjWriter, RoundTripsDoublesExactly) {
  TriMesh m = testing::noisy_sphere(20, 30);
  m.point(VertexHandle(3)) = Vec3(1e-300, -5e-324, 1.7976931348623157e308);
  m.point(VertexHandle(4)) = Vec3(0.1, 1.0 / 3.0, -0.0);
  const std::string bytes = encode_mesh(m, MeshFormat::obj);
  TriMesh back = read_obj(bytes);
  ASSERT_EQ(back.n_vertices(), m.n_vertices());
  ASSERT_EQ(back.n_faces(), m.n_faces());
  for (auto v : m.vertices()) ASSERT_EQ(back.point(v), m.point(v)) << v.idx();
  for (auto f : m.faces()) {
    auto a = m.fv_range(f).to_vector(), b = back.fv_range(FaceHandle(f.idx())).to_vector();
    ASSERT_EQ(a, b);
  }
  EXPECT_EQ(encode_mesh(back, MeshFormat::obj), bytes);
}

// ---- the repair on decode (DecodeOptions::repair, on in remesh-client's jobs) ----

// A 4 x 2 strip of unit squares in z = 0 (vertex 5 j + i + 1 at (i, j, 0)) with a flap of two
// triangles hanging below its middle edge (7, 8), first or last in the file. The edge has three
// faces and both of its ends are interior vertices of the strip.
std::string strip_with_flap_obj(bool flap_first) {
  std::string s;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) s += "v " + std::to_string(i) + " " + std::to_string(j) + " 0\n";
  s += "v 1.5 1.3 -0.8\nv 2.2 1.5 -1\n";
  const std::string flap = "f 7 8 16\nf 8 17 16\n";
  if (flap_first) s += flap;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      const int a = 5 * j + i + 1;
      s += "f " + std::to_string(a) + " " + std::to_string(a + 1) + " " + std::to_string(a + 6) +
           "\nf " + std::to_string(a) + " " + std::to_string(a + 6) + " " + std::to_string(a + 5) +
           "\n";
    }
  if (!flap_first) s += flap;
  return s;
}

TEST(ObjReader, RepairSplitsTheEndsOfAFlapIntoOneVertexPerFan) {
  for (bool flap_first : {false, true}) {
    SCOPED_TRACE(flap_first ? "flap first" : "flap last");
    DecodeReport r;
    const TriMesh m = read_obj(strip_with_flap_obj(flap_first), &r, {.repair = true});
    EXPECT_EQ(m.n_faces(), 18u);
    EXPECT_EQ(m.n_vertices(), 19u);
    EXPECT_EQ(r.repair.non_manifold_edges_split, 1);
    EXPECT_EQ(r.repair.pinched_vertices_split, 2);  // vertices 7 and 8: the strip's, the flap's
    EXPECT_EQ(r.repair.vertices_added, 2);
    EXPECT_EQ(r.repair.faces_detached, 0);
    // The pipeline's input check refuses any non-manifold vertex ("its faces form several
    // separate fans"), as it did here when a detached face had left two of them.
    const ValidationReport v = validate(m);
    EXPECT_TRUE(v.ok()) << v.summary();
    EXPECT_EQ(v.n_components, 2);
    EXPECT_EQ(v.n_boundary_loops, 2);
  }
  // Without repair the file is refused at the flap's face on the edge.
  EXPECT_THROW(read_obj(strip_with_flap_obj(false)), TopologyError);
}

// ---- malformed inputs: error type and message (line number and what is wrong) ----

enum class Err { invalid, topology };
struct Bad {
  const char* name;
  std::string obj;
  Err type;
  std::vector<std::string> message_parts;
};

const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

std::vector<Bad> bad_inputs() {
  return {
      {"empty", "", Err::invalid, {"empty input"}},
      {"only_comments", "# nothing\n\n", Err::invalid, {"no faces"}},
      {"vertices_only", kTri, Err::invalid, {"no faces", "3 vertices"}},
      {"bad_number", "v 0 0 0\nv 1 x 0\nv 0 1 0\nf 1 2 3\n", Err::invalid,
       {"line 2:", "bad number", "'x'"}},
      {"number_with_junk", "v 0 0 0\nv 1 0 0\nv 0 1.5q 0\nf 1 2 3\n", Err::invalid,
       {"line 3:", "bad number"}},
      {"too_few_coords", "v 0 0 0\nv 1 0\nv 0 1 0\nf 1 2 3\n", Err::invalid,
       {"line 2:", "3 coordinates"}},
      {"nan", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", Err::invalid, {"line 2:", "non-finite"}},
      {"inf", "v 0 0 0\nv 1 0 0\nv 0 -inf 0\nf 1 2 3\n", Err::invalid,
       {"line 3:", "non-finite"}},
      {"overflow", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n", Err::invalid,
       {"line 2:", "out of range"}},
      {"index_zero", kTri + "f 0 1 2\n", Err::invalid, {"line 4:", "index 0"}},
      {"index_too_large", kTri + "f 1 2 3\nf 1 2 7\n", Err::invalid,
       {"line 5:", "index 7", "out of range"}},
      {"relative_too_far", kTri + "f -1 -2 -4\n", Err::invalid,
       {"line 4:", "relative", "-4", "out of range"}},
      {"two_vertex_face", kTri + "\nf 1 2\n", Err::invalid, {"line 5:", "at least 3", "got 2"}},
      {"empty_face", kTri + "f\n", Err::invalid, {"line 4:", "got 0"}},
      {"bad_index_token", kTri + "f 1 2 a\n", Err::invalid, {"line 4:", "bad vertex index", "'a'"}},
      {"bad_index_suffix", kTri + "f 1 2 3x\n", Err::invalid, {"line 4:", "bad vertex index"}},
      {"degenerate", kTri + "f 1 2 2\n", Err::invalid, {"line 4:", "degenerate", "2 repeated"}},
      {"degenerate_polygon", kTri + "v 1 1 0\nf 1 2 3 1\n", Err::invalid,
       {"line 5:", "degenerate"}},
      {"crlf_line_count", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 2 3\r\nf 1 2 9\r\n", Err::invalid,
       {"line 5:", "index 9"}},
      {"non_manifold_edge", kTri + "v 0 0 1\nv 0 0 -1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n",
       Err::topology, {"line 8:", "vertices 1 2 5", "2-manifold"}},
      {"inconsistent_orientation", kTri + "v 1 1 0\nf 1 2 3\n# flipped neighbour\nf 2 3 4\n",
       Err::topology, {"line 7:", "vertices 2 3 4", "orientation"}},
      {"duplicate_face", kTri + "f 1 2 3\nf 1 2 3\n", Err::topology, {"line 5:"}},
      {"topology_in_polygon", kTri + "v 1 1 0\nv 2 2 0\nf 1 2 3\nf 4 5 2 3\n", Err::topology,
       {"line 7:"}},
      // Statements continued with a backslash: errors name the line the statement starts on,
      // and the lines after it keep their numbers.
      {"continued_face_bad_index", kTri + "f 1 \\\n 2 \\\n x\n", Err::invalid,
       {"line 4:", "bad vertex index", "'x'"}},
      {"continued_crlf_bad_index", "v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\nf 1 \\\r\n2 \\\r\n9\r\n",
       Err::invalid, {"line 4:", "index 9"}},
      {"after_continued_vertex", "v 0 0 \\\n0\nv 1 0 \\\n 0\nv 0 1 0\nf 1 2 3\nf 1 2 0\n",
       Err::invalid, {"line 7:", "index 0"}},
      {"continued_vertex_too_few", kTri + "v 1 \\\n 2\nf 1 2 3\n", Err::invalid,
       {"line 4:", "3 coordinates"}},
      {"continued_topology", kTri + "v 0 0 1\nv 0 0 -1\nf 1 2 3\nf 2 1 \\\n 4\nf 1 \\\n 2 5\n",
       Err::topology, {"line 9:", "vertices 1 2 5"}},
  };
}

class ObjMalformed : public ::testing::TestWithParam<Bad> {};

TEST_P(ObjMalformed, ThrowsTypedErrorSayingWhatAndWhere) {
  const Bad& b = GetParam();
  std::string msg;
  bool right_type = false;
  try {
    read_obj(b.obj);
    FAIL() << "no exception for " << b.name;
  } catch (const InvalidInput& e) {
    right_type = b.type == Err::invalid;
    msg = e.what();
  } catch (const TopologyError& e) {
    right_type = b.type == Err::topology;
    msg = e.what();
  }
  EXPECT_TRUE(right_type) << b.name << ": wrong exception type, message: " << msg;
  for (const auto& part : b.message_parts)
    EXPECT_NE(msg.find(part), std::string::npos) << b.name << ": '" << part << "' not in: " << msg;
}

INSTANTIATE_TEST_SUITE_P(Table, ObjMalformed, ::testing::ValuesIn(bad_inputs()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace remesh::io

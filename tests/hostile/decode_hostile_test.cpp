// Hostile and malformed mesh bytes for every decoder: empty, truncated, random, NaN/Inf,
// indices near 2^31 and 2^63, duplicate vertices, non-manifold and misoriented faces. Each test
// checks the exception TYPE and that the message names the format and the element (OBJ: the
// line). Bombs (inputs that claim huge meshes): decode_bomb_test.cpp.
#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/mesh/validate.h"
#include "core/shapes/generators.h"
#include "tests/hostile/alloc_tracker.h"
#include "tests/hostile/hostile_util.h"

namespace remesh::hostile {
namespace {

using io::MeshFormat;
constexpr MeshFormat kAll[] = {MeshFormat::obj, MeshFormat::draco, MeshFormat::ply,
                               MeshFormat::off, MeshFormat::stl, MeshFormat::glb};

/// Each format's encoding of a small closed mesh (both PLY/STL flavours).
struct Encoded {
  MeshFormat format;
  std::string label;
  std::string bytes;
};
std::vector<Encoded> encodings() {
  const TriMesh m = shapes::icosphere(1);
  return {{MeshFormat::obj, "obj", io::encode_mesh(m, MeshFormat::obj)},
          {MeshFormat::draco, "draco", io::encode_mesh(m, MeshFormat::draco)},
          {MeshFormat::draco, "draco-seq",
           io::encode_mesh(m, MeshFormat::draco, {.draco_compression_level = 10})},
          {MeshFormat::ply, "ply-bin", io::encode_mesh(m, MeshFormat::ply, {.binary = true})},
          {MeshFormat::ply, "ply-ascii", io::encode_mesh(m, MeshFormat::ply, {.binary = false})},
          {MeshFormat::off, "off", io::encode_mesh(m, MeshFormat::off)},
          {MeshFormat::stl, "stl-bin", io::encode_mesh(m, MeshFormat::stl, {.binary = true})},
          {MeshFormat::stl, "stl-ascii", io::encode_mesh(m, MeshFormat::stl, {.binary = false})},
          {MeshFormat::glb, "glb-draco", io::encode_mesh(m, MeshFormat::glb)},
          {MeshFormat::glb, "glb-plain", io::encode_mesh(m, MeshFormat::glb, {.glb_draco = false})}};
}

// A PLY polygon whose first fan cannot be added and that repeats a corner: the decoder's other
// fans of it made a triangle with a repeated vertex, on which OpenMesh's add_face stops on an
// assertion (openmesh_fuzz found it; the file is its input). Now: refused naming a face with
// repair off, decoded with repair on.
TEST(HostileDecode, PolygonWithARepeatedCornerIsRefannedWithoutADegenerateTriangle) {
  std::ifstream in(std::string(REMESH_REAL_DATA) + "/fuzz/refan-repeated-corner.ply",
                   std::ios::binary);
  ASSERT_TRUE(in);
  const std::string ply((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  try {
    (void)io::decode_mesh(ply, MeshFormat::ply, {.repair = false});
    ADD_FAILURE() << "repair off: accepted";
  } catch (const TopologyError& e) {
    EXPECT_NE(std::string(e.what()).find("face"), std::string::npos) << e.what();
  }
  const TriMesh m = io::decode_mesh(ply, MeshFormat::ply, {.repair = true});
  EXPECT_GT(m.n_faces(), 0u);
  for (const auto f : m.faces()) {
    std::vector<int> v;
    for (const auto u : m.fv_range(f)) v.push_back(u.idx());
    ASSERT_EQ(v.size(), 3u);
    EXPECT_TRUE(v[0] != v[1] && v[1] != v[2] && v[0] != v[2]) << "face " << f.idx();
  }
}

TEST(HostileDecode, EmptyInputIsInvalidInputNamingTheFormat) {
  for (MeshFormat f : kAll)
    expect_throws<InvalidInput>([&] { io::decode_mesh("", f); }, {format_label(f), "empty"});
}

/// Truncations of every encoding whose label is in `labels`: each decodes to a valid mesh (text
/// formats ending on a line boundary) or throws a typed error.
void check_truncations(std::initializer_list<std::string_view> labels) {
  for (const auto& e : encodings()) {
    if (std::find(labels.begin(), labels.end(), e.label) == labels.end()) continue;
    const size_t n = e.bytes.size();
    for (size_t len : {size_t{1}, size_t{7}, size_t{16}, size_t{40}, size_t{84}, n / 3, n / 2,
                       n - 13, n - 1}) {
      if (len >= n) continue;
      const std::string cut = e.bytes.substr(0, len);
      const std::string ctx = e.label + " truncated to " + std::to_string(len) + " of " +
                              std::to_string(n) + " bytes";
      TriMesh m;
      const bool ok = succeeds_or_typed_error([&] { m = io::decode_mesh(cut, e.format); }, ctx);
      if (!ok) continue;
      // Text formats may legitimately end early on a line boundary: a smaller valid mesh.
      EXPECT_TRUE(e.format == MeshFormat::obj || e.label == "ply-ascii" || e.format == MeshFormat::off ||
                  e.label == "stl-ascii")
          << ctx << ": a truncated binary mesh decoded without error";
      EXPECT_TRUE(validate(m).ok()) << ctx;
      EXPECT_LE(m.n_faces(), 80u) << ctx;
    }
  }
}

TEST(HostileDecode, TruncatedInputNeverCrashesAndBinaryTruncationIsRefused) {
  check_truncations({"obj", "draco", "draco-seq", "ply-bin", "ply-ascii", "stl-ascii",
                     "glb-draco", "glb-plain"});
}

// DEFECT (core/io/openmesh_formats.cpp, decode_openmesh, OFF): an OFF input without counts
// (the 1-byte input "O", or "OFF\n") makes OpenMesh's OFF reader use uninitialized nV/nF
// (`_in >> nV` on a stream already at EOF leaves them unset) and reserve() for them: a 51 GB
// allocation, std::bad_alloc escaping decode_mesh (ASan: out-of-memory abort). Fix: parse the
// OFF header ("[ST][C][N][4][n]OFF", then nV nF nE) ourselves before OpenMesh, refusing
// missing/non-numeric counts (InvalidInput "OFF: header ...") and check_limits(nV, nF).
// DEFECT (same file, binary STL): a truncated binary STL decodes "successfully" into a mesh
// that validate() rejects (OpenMesh reads the missing triangles as garbage); see the STL count
// defect below for the fix (require 84 + 50 n == size).
TEST(HostileDecode, TruncatedOffAndBinaryStlAreRefused) {
  check_truncations({"off", "stl-bin"});
  expect_throws<InvalidInput>([] { io::decode_mesh("O", MeshFormat::off); }, {"OFF"});
}

TEST(HostileDecode, TruncatedBinaryPlyIsRefused) {
  const std::string bytes = io::encode_mesh(shapes::icosphere(1), MeshFormat::ply, {.binary = true});
  expect_throws<InvalidInput>([&] { io::decode_mesh(bytes.substr(0, bytes.size() - 1), MeshFormat::ply); },
                              {"PLY"});
}

void check_random_bytes(std::initializer_list<MeshFormat> formats) {
  std::mt19937 rng(2024);
  for (MeshFormat f : formats)
    for (int i = 0; i < 60; ++i) {
      std::string s(1 + rng() % 600, '\0');
      for (char& c : s) c = static_cast<char>(rng());
      // Plausible magic for some inputs.
      if (i % 3 == 1)
        s.replace(0, 0, f == MeshFormat::ply   ? "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n"
                        : f == MeshFormat::off ? "OFF\n"
                        : f == MeshFormat::draco ? "DRACO\x02\x02\x01\x01"
                        : f == MeshFormat::glb   ? std::string("glTF\x02\0\0\0", 8)
                                                 : "solid x\n");
      succeeds_or_typed_error([&] { (void)io::decode_mesh(s, f); },
                              format_label(f) + " random #" + std::to_string(i));
    }
}

TEST(HostileDecode, RandomBytesGiveTypedErrorsOnly) {
  check_random_bytes({MeshFormat::obj, MeshFormat::draco, MeshFormat::glb});
}

// Random bytes as PLY/OFF/STL run into the OFF/STL/PLY defects of this file (hangs on trusted
// header counts, uninitialized OFF counts): the test did not finish in 200 s.
TEST(HostileDecode, RandomBytesGiveTypedErrorsOnlyPlyOffStl) {
  check_random_bytes({MeshFormat::ply, MeshFormat::off, MeshFormat::stl});
}

void check_mutations(std::initializer_list<std::string_view> labels) {
  std::mt19937 rng(99);
  for (const auto& e : encodings())
    for (int i = 0; i < 20; ++i) {
      if (std::find(labels.begin(), labels.end(), e.label) == labels.end()) break;
      std::string s = e.bytes;
      const size_t from = 0;
      for (int k = 0; k < 1 + i % 4; ++k)
        s[from + rng() % (s.size() - from)] = static_cast<char>(rng());
      TriMesh m;
      if (!succeeds_or_typed_error([&] { m = io::decode_mesh(s, e.format); },
                                   e.label + " mutation #" + std::to_string(i)))
        continue;
      // Mutated positions may make zero-area faces (geometry, not the decoder's business), but
      // never a non-manifold-edge or misoriented mesh, nor a non-finite point. A non-manifold
      // (bowtie) vertex is representable and left to validate(), as for OBJ
      // (NonManifoldVertexIsRefusedNamingTheVertex): a mutated STL corner position splits a
      // vertex and can leave one with two boundary gaps.
      const auto r = validate(m);
      for (IssueKind k : {IssueKind::kNonFiniteCoordinate, IssueKind::kNonManifoldEdge,
                          IssueKind::kInconsistentOrientation})
        EXPECT_EQ(r.count(k), 0u) << e.label << " mutation #" << i << ": " << r.summary();
    }
}

TEST(HostileDecode, MutatedValidMeshesGiveTypedErrorsOnly) {
  check_mutations({"obj", "draco", "draco-seq", "ply-bin", "ply-ascii", "glb-draco", "glb-plain"});
}

// Mutated OFF/STL counts hit the trusted-header-count defects below (hang / huge allocation).
TEST(HostileDecode, MutatedOffAndStlGiveTypedErrorsOnly) {
  check_mutations({"off", "stl-bin", "stl-ascii"});
}

// ---- OBJ indices and coordinates -------------------------------------------------------------


TEST(HostileObj, IndicesNear2To31And2To63NameTheLine) {
  for (const char* idx : {"2147483647", "2147483648", "4294967297", "9223372036854775807",
                          "9223372036854775808", "99999999999999999999999", "-2147483649",
                          "-9223372036854775808", "-9223372036854775809"}) {
    const std::string obj = kTri + "f 1 2 " + idx + "\n";
    const std::string msg =
        expect_throws<InvalidInput>([&] { io::decode_mesh(obj, MeshFormat::obj); }, {"OBJ line 4"});
    EXPECT_THAT(msg, ::testing::AnyOf(::testing::HasSubstr("out of range"),
                                      ::testing::HasSubstr("bad vertex index")))
        << idx;
  }
  // 2^32 + 1 must not wrap around to index 1.
  expect_throws<InvalidInput>(
      [&] { io::decode_mesh(kTri + "f 4294967298 2 3\n", MeshFormat::obj); }, {"OBJ line 4"});
}

TEST(HostileObj, ZeroAndRelativeOutOfRangeIndices) {
  expect_throws<InvalidInput>([&] { io::decode_mesh(kTri + "f 0 1 2\n", MeshFormat::obj); },
                              {"OBJ line 4", "index 0"});
  expect_throws<InvalidInput>([&] { io::decode_mesh(kTri + "f -1 -2 -4\n", MeshFormat::obj); },
                              {"OBJ line 4", "-4"});
  expect_throws<InvalidInput>([&] { io::decode_mesh(kTri + "f 1 2 4\n", MeshFormat::obj); },
                              {"OBJ line 4", "out of range"});
}

TEST(HostileObj, NonFiniteCoordinatesNameTheLine) {
  for (const char* x : {"nan", "NaN", "inf", "-inf", "infinity", "1e400", "-1e999"}) {
    const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 " + std::string(x) + " 0\nf 1 2 3\n";
    expect_throws<InvalidInput>([&] { io::decode_mesh(obj, MeshFormat::obj); }, {"OBJ line 3"});
  }
}

TEST(HostileObj, TinyAndHugeCoordinatesAreRead) {
  for (double s : {1e-9, 1e9, 1e-300, 1e300}) {
    TriMesh m = shapes::icosphere(1, s);
    const TriMesh back = io::decode_mesh(io::encode_mesh(m, MeshFormat::obj), MeshFormat::obj);
    ASSERT_EQ(back.n_vertices(), m.n_vertices());
    for (auto v : m.vertices()) EXPECT_EQ(back.point(v), m.point(v)) << "scale " << s;
  }
}

TEST(HostileObj, SubnormalCoordinateIsRead) {
  // 1e-310 is a valid (subnormal) double: it must be read, not refused as "out of range".
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1e-310 1 0\nf 1 2 3\n";
  const TriMesh m = io::decode_mesh(obj, MeshFormat::obj);
  EXPECT_EQ(m.point(VertexHandle(2))[0], 1e-310);
}

TEST(HostileObj, DuplicateVerticesAreKept) {
  // Two vertices at the same position, both used: a valid (if odd) mesh; nothing is merged.
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 0\nv 0 -1 0\nf 1 2 3\nf 4 5 2\n";
  io::DecodeReport r;
  const TriMesh m = io::decode_mesh(obj, MeshFormat::obj, {}, &r);
  EXPECT_EQ(m.n_vertices(), 5u);
  EXPECT_EQ(m.n_faces(), 2u);
}

TEST(HostileObj, NonManifoldEdgeNamesTheLine) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\n"
                          "f 1 2 3\nf 2 1 4\nf 1 2 5\n";
  expect_throws<TopologyError>([&] { io::decode_mesh(obj, MeshFormat::obj); }, {"OBJ line 8"});
}

TEST(HostileObj, InconsistentOrientationNamesTheLine) {
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nf 1 2 3\nf 1 2 4\n";
  expect_throws<TopologyError>([&] { io::decode_mesh(obj, MeshFormat::obj); }, {"OBJ line 6"});
}

TEST(HostileObj, DuplicateFaceNamesTheLine) {
  const std::string obj = kTri + "f 1 2 3\nf 1 2 3\n";
  expect_throws<TopologyError>([&] { io::decode_mesh(obj, MeshFormat::obj); }, {"OBJ line 5"});
}

TEST(HostileObj, DegenerateFaceNamesTheLine) {
  expect_throws<InvalidInput>([&] { io::decode_mesh(kTri + "f 1 2 2\n", MeshFormat::obj); },
                              {"OBJ line 4", "degenerate"});
  expect_throws<InvalidInput>([&] { io::decode_mesh(kTri + "f 1 2\n", MeshFormat::obj); },
                              {"OBJ line 4", "at least 3"});
}

TEST(HostileObj, NonManifoldVertexIsRefusedNamingTheVertex) {
  // Bowtie: two triangles that share only vertex 1. Either the decoder refuses it, or
  // validation of the decoded mesh names the vertex (index 0).
  const std::string obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\nf 1 2 3\nf 1 4 5\n";
  TriMesh m;
  try {
    m = io::decode_mesh(obj, MeshFormat::obj);
  } catch (const TopologyError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("OBJ line"));
    return;
  }
  // Accepted (OpenMesh represents a vertex with two boundary gaps): validate must flag it.
  const auto report = validate(m);
  ASSERT_GE(report.count(IssueKind::kNonManifoldVertex), 1u) << report.summary();
  expect_throws<TopologyError>([&] { require_valid(m); }, {"vertex 0"});
}
// Regression (found by draco_fuzz): a 229-byte Draco mesh whose POSITION attribute is of type
// bool; libdraco converted it by loading bytes such as 77 as bool (undefined behaviour, UBSan).
// Positions must be numeric.
TEST(HostileDraco, BoolPositionAttributeIsRefused) {
  const std::string mesh(
      "\x44\x52\x41\x43\x4f\x02\x02\x01\x00\x00\x00\x14\x0c\x01\x00\x0b\x05\x00\x05\x01\x4e\x36\x72\x65\x6d\x65\x73\x68\x31\x33\x4c\x69"
      "\x6f\x69\x74\x45\x78\x63\x65\x65\x64\x65\x64\x45\x03\x09\x04\x03\x04\x02\x03\x02\x06\x23\x06\x08\x03\x08\x09\x04\x09\x05\x02\x02"
      "\x04\x06\x0b\x0a\x08\x06\x07\x09\x08\x01\x01\x01\x00\x0b\x03\x00\x00\x00\x00\x00\x4d\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00"
      "\xff\xf1\x6c\xff\xff\xff\x28\xc7\x07\xff\x03\xd8\xff\x77\x3c\x01\x00\x00\x00\x00\x00\x44\x52\x51\x43\x4f\x02\x00\x01\x01\x02\x00"
      "\x07\xd4\xee\x51\x0b\xff\xff\xff\xc3\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\x00\xff\xc3\x00\x00\x00\x00\x00\x00\x04\x00"
      "\x00\x00\x00\x00\x00\x00\x00\x00\xf9\x00\x09\x00\x00\x02\x00\x01\x01\x00\x0f\x37\x01\x40\x01\x00\x72\x58\x00\xe0\xff\x97\xc3\x00"
      "\x00\x00\x60\x00\x00\x8d\xa7\x1c\xf6\xff\x03\xdf\x00\xe5\x30\x00\xf9\xfc\x05\xff\x03\x08\x09\x04\x09\x05\x02\xbf\x40\xc4\x59\xbf"
      "\x40\xc4\xd9\x3f\x0e",
      229);
  ASSERT_EQ(mesh.substr(0, 5), "DRACO");
  expect_throws<InvalidInput>([&] { io::decode_mesh(mesh, MeshFormat::draco); },
                              {"Draco", "POSITION", "bool", "numeric"});
}

// DEFECT (core/io/openmesh_formats.cpp, decode_openmesh): a PLY header that never reaches
// "end_header" (truncated or corrupted header, e.g. 53 bytes "ply\nformat ascii 1.0\nelement
// vertex 3\nproperty float x\n") makes OpenMesh's _PLYReader_::can_u_read loop forever at EOF:
// the worker never returns (found by openmesh_fuzz). Fix: before IOManager().read, require
// the bytes to start with "ply" and to contain "end_header" followed by '\n' (or "\r\n")
// within the first, say, 64 KiB; else InvalidInput("PLY: header has no end_header").
TEST(HostileDecode, PlyWithoutEndHeaderIsRefusedQuickly) {
  const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n";
  const auto t0 = std::chrono::steady_clock::now();
  expect_throws<InvalidInput>([&] { io::decode_mesh(ply, MeshFormat::ply); }, {"PLY"});
  EXPECT_LT(seconds_since(t0), 1.0);
}

// Found by openmesh_fuzz: a malformed header line segfaulted inside OpenMesh's can_u_read.
// The header grammar is validated before anything else reads it.
TEST(HostileDecode, MalformedPlyHeaderNamesTheLine) {
  const std::string ply = "ply\nformat ascii 1.0\nel[ement vertex 48\nproperty float x\nend_header\n";
  expect_throws<InvalidInput>([&] { io::decode_mesh(ply, MeshFormat::ply); },
                              {"PLY header line 3"});
  for (const char* bad : {"ply\nformat ascii 2.0\nend_header\n",
                          "ply\nformat ascii 1.0\nelement vertex -3\nend_header\n",
                          "ply\nformat ascii 1.0\nelement vertex 3\nproperty flot x\nend_header\n",
                          "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
                          "ply\nformat ascii 1.0\nelement vertex 3 4\nend_header\n",
                          "plyx\nformat ascii 1.0\nend_header\n"})
    expect_throws<InvalidInput>([&] { io::decode_mesh(bad, MeshFormat::ply); }, {"PLY header"});
}

// ---- NaN / Inf in binary formats --------------------------------------------------------------

// DEFECT (core/io/openmesh_formats.cpp, decode_openmesh, STL): a binary STL with NaN
// coordinates is refused as "STL: no faces (1 vertices read; malformed input?)": OpenMesh's STL
// reader merges vertices in a std::map keyed by float position (NaN breaks its ordering) and
// skips the resulting degenerate triangles, so our non-finite check never sees the NaN. Fix:
// for binary STL, scan the 50-byte records (offset 84 + 50 t + 12 .. + 48) for non-finite
// floats before OpenMesh, throwing InvalidInput("STL triangle t: non-finite coordinate").
TEST(HostileDecode, NonFiniteCoordinatesInBinaryStlNameTheTriangle) {
  const std::string good = io::encode_mesh(shapes::icosphere(0), MeshFormat::stl, {.binary = true});
  std::string s = good;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(s.data() + 84 + 50 * 3 + 12, &nan, 4);  // triangle 3, first corner x
  expect_throws<InvalidInput>([&] { io::decode_mesh(s, MeshFormat::stl); }, {"STL", "non-finite"});
}

TEST(HostileDecode, NonFiniteCoordinatesInBinaryFormatsNameTheVertex) {
  // A tetrahedron whose coordinates are 1.5 exactly: patch every float 1.5 to NaN / +Inf.
  TriMesh m;
  VertexHandle v[4] = {m.add_vertex({0, 0, 0}), m.add_vertex({1.5, 0, 0}),
                       m.add_vertex({0, 1.5, 0}), m.add_vertex({0, 0, 1.5})};
  m.add_face(v[0], v[2], v[1]);
  m.add_face(v[0], v[1], v[3]);
  m.add_face(v[0], v[3], v[2]);
  m.add_face(v[1], v[2], v[3]);
  const float one_half = 1.5f;
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    for (const MeshFormat f : {MeshFormat::ply, MeshFormat::draco}) {
      std::string s = io::encode_mesh(m, f, {.binary = true});
      int patched = 0;
      for (size_t i = 0; i + 4 <= s.size(); ++i)
        if (std::memcmp(s.data() + i, &one_half, 4) == 0) {
          std::memcpy(s.data() + i, &bad, 4);
          ++patched;
        }
      if (patched == 0) continue;  // (Draco may not store the raw float)
      expect_throws<InvalidInput>([&] { io::decode_mesh(s, f); }, {format_label(f), "vertex"});
    }
  }
  for (const char* x : {"nan", "inf"}) {
    const std::string ply = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                            "property float y\nproperty float z\nelement face 1\n"
                            "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 " +
                            std::string(x) + " 0\n3 0 1 2\n";
    TriMesh out;
    // OpenMesh's ASCII parser may read "nan" as 0 and fail the stream; either way not a crash,
    // and never a mesh with a non-finite point.
    if (succeeds_or_typed_error([&] { out = io::decode_mesh(ply, MeshFormat::ply); }, x)) {
      for (auto vh : out.vertices()) EXPECT_TRUE(out.point(vh).allFinite());
    }
  }
}

}  // namespace
}  // namespace remesh::hostile

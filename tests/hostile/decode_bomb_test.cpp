// Decoder "bombs": small inputs that claim or expand to huge meshes (vertex, face and corner
// counts in OBJ, Draco, PLY, OFF and STL headers). Each test checks the exception TYPE, that
// the message names the format and the limit, and (AllocationScope) that the decoder refused
// before allocating for the claim. Malformed (but not huge) inputs: decode_hostile_test.cpp.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "tests/hostile/alloc_tracker.h"
#include "tests/hostile/hostile_util.h"
#include "tests/support/draco_bomb.h"

namespace remesh::hostile {
namespace {

using io::MeshFormat;


TEST(HostileBomb, ObjVertexStatementsOverLimitRefusedBeforeAllocation) {
  std::string s;
  s.reserve(2'000'000);
  for (int i = 0; i < 1'000'000; ++i) s += "v\n";  // 2 MB, a million vertex statements
  AllocationScope scope;
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(s, MeshFormat::obj, {.max_vertices = 1000}); },
      {"OBJ", "max_vertices", "1000000"});
  EXPECT_LT(scope.peak_bytes(), size_t{1} << 20) << "allocated before refusing";
}

// Same defect as ObjMillionCornerFaceDecodesOrIsRefusedQuickly: measured > 60 s (ASan
// build) for 100k corners with max_faces = 1000, before LimitExceeded.
TEST(HostileBomb, ObjFaceWithManyCornersOverFaceLimitRefusedQuickly) {
  // One face statement with 100k corners = 99,998 triangles, with max_faces = 1000.
  std::string s;
  for (int i = 0; i < 100'000; ++i) s += "v " + std::to_string(i) + " " + std::to_string(i % 7) + " 0\n";
  s += "f";
  for (int i = 1; i <= 100'000; ++i) s.append(1, ' ').append(std::to_string(i));
  s += "\n";
  const auto t0 = std::chrono::steady_clock::now();
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(s, MeshFormat::obj, {.max_faces = 1000}); }, {"OBJ", "max_faces"});
  EXPECT_LT(seconds_since(t0), 2.0) << "the face's corners are checked before the limit";
}

// DEFECT (core/io/obj_format.cpp, ObjParser::parse_face): the repeated-index check is a double
// loop over the face's corners, O(k^2), and runs before the max_faces check; OpenMesh's fan
// add_face from one corner is O(k^2) as well (find_halfedge scans the growing valence). A 7 MB
// OBJ with one million-corner face keeps a worker busy for hours. Fix: check duplicates with a
// sort/hash (O(k log k)), check max_faces first, and cap corners per face (e.g.
// DecodeOptions::max_face_vertices, default 65536 -> LimitExceeded naming the line).
TEST(HostileBomb, ObjMillionCornerFaceDecodesOrIsRefusedQuickly) {
  std::string s;
  const int k = 1'000'000;
  for (int i = 0; i < k; ++i) {
    const double t = 6.283185307179586 * i / k;
    s += "v " + std::to_string(std::cos(t)) + " " + std::to_string(std::sin(t)) + " 0\n";
  }
  s += "f";
  for (int i = 1; i <= k; ++i) s.append(1, ' ').append(std::to_string(i));
  s += "\n";
  const auto t0 = std::chrono::steady_clock::now();
  succeeds_or_typed_error([&] { (void)io::decode_mesh(s, MeshFormat::obj); }, "million-corner face");
  EXPECT_LT(seconds_since(t0), 10.0);
}

using test_support::draco_face_bomb;

TEST(HostileBomb, DracoHeaderClaimingManyFacesGivesTypedError) {
  const std::string bomb = draco_face_bomb(1'000'000);
  EXPECT_LT(bomb.size(), 200u);
  succeeds_or_typed_error([&] { (void)io::decode_mesh(bomb, MeshFormat::draco); }, "Draco bomb");
}

// DEFECT (core/io/draco_format.cpp, decode_draco): DecodeOptions limits are checked after
// draco::Decoder::DecodeMeshFromBuffer, which allocates the corner table for the header's
// num_faces (up to 715 million faces = ~17 GB, zero-filled) before reading a single symbol.
// Measured (ASan build): a 180-byte file claiming 4e6 faces -> 159 MB RSS, 3.4 s; claiming
// 1e8 faces -> killed at libFuzzer's 2 GB RSS limit. A 180-byte upload can OOM-kill the server. Fix: before decoding, parse the header
// ("DRACO", version, type, method, flags; edgebreaker: traverser byte, varints
// num_encoded_vertices and num_faces; sequential: varints num_faces, num_points) and call
// check_limits() on the claimed counts, and refuse claims above a bytes-based bound.
TEST(HostileBomb, DracoHeaderClaimingManyFacesRefusedBeforeAllocation) {
  const std::string bomb = draco_face_bomb(4'000'000);
  AllocationScope scope;
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(bomb, MeshFormat::draco, {.max_faces = 1000}); },
      {"Draco", "max_faces"});
  EXPECT_LT(scope.peak_bytes(), size_t{16} << 20);
}

// Regression (found by draco_fuzz): a 589-byte file of bitstream 1.2 with the metadata flag,
// a header layout the count check did not parse; libdraco then sized its corner table from
// the unchecked counts and took more than 2 GB. Such headers are now refused up front.
TEST(HostileBomb, DracoHeaderOutsideTheCheckedLayoutsIsRefusedBeforeAllocation) {
  const std::string bomb(
      "\x44\x52\x41\x43\x4f\x01\x02\x01\x01\x03\xff\x00\x00\x42\x3c\x00\x3c\x02\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x5d\xd7\x75\xdd\x61\x22\x03\x22\x24\x04\x23\x22\x02\x24\x90\x23\x22\x23\x24"
      "\x03\x24\x26\x4f\x25\x24\x41\x52\xd7\x02\x06\x43\x02\x26\x25\x24\x25\x26\x03\x26\x28\x06\x27\x26\x08\x28\x5a\x26\x27\x28\x03\x28"
      "\x20\x08\x29\x28\x09\x20\x29\x28\x29\x20\x04\x21\x19\x09\x16\x00\x3c\x02\x00\x00\x00\x00\x00\x00\x00\x80\x00\x37\x21\x66\x00\x40"
      "\x60\x00\x00\x6b\xd7\x75\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x00\x00\x00\x00\x00\x00\x00\x80\x00\x37\x21\x66\x00\x40\x60\x00\x00\x6b\xd7\x75\x07\x00\x00\x00\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x21\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x5d\xd7\x75\xdd\x61\x22\x03\x22\x24\x04\x23\x22\x02\x24\x90\x23\x22\x23\x24\x03\x24\x26\x4f\x25\x24\x41\x52\xd7"
      "\x02\x06\x43\x02\x26\x25\x24\x25\x26\x03\x26\x28\x06\x27\x26\x08\x28\x5a\x26\x27\x28\x03\x28\x20\x08\x29\x28\x09\x20\x29\x28\x29"
      "\x20\x04\x21\x19\x09\x16\x00\x3c\x02\x00\x00\x00\x00\x00\x00\x00\x80\x00\x37\x21\x66\x00\x40\x60\x00\x00\x6b\xd7\x75\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x5d\xd7\x75\xdd\x61"
      "\x22\x03\x22\x24\x04\x23\x22\x02\x24\xdd\xd7\x23\x24\x03\x24\x26\x4f\x25\x24\x41\x52\x02\x01\xbd\xfd\xd9\x25\x24\x25\x26\x03\x26"
      "\x28\x06\x27\x26\x03\x03\x03\x03\x03\x07\x03\x03\x03\x03\x03\x03\x03\x03\x03\x03\x03\x03\x03\x19\x09\x00\x00\x00\x75\x06\x06\x06"
      "\x06\x06\x06\x06\x06\x06\x06\x06\x06\x06\x6d\x40\x0b",
      589);
  ASSERT_EQ(bomb.substr(0, 7), std::string("DRACO\x01\x02", 7));
  AllocationScope scope;
  expect_throws<InvalidInput>([&] { io::decode_mesh(bomb, MeshFormat::draco); },
                              {"Draco", "bitstream 1.2 with metadata", "not supported"});
  EXPECT_LT(scope.peak_bytes(), size_t{16} << 20);
}

std::string off_face_count_bomb(unsigned claimed_faces) {
  return "OFF\n3 " + std::to_string(claimed_faces) + " 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
}

TEST(HostileBomb, OffHeaderClaimingManyFacesGivesTypedError) {
  succeeds_or_typed_error(
      [&] { (void)io::decode_mesh(off_face_count_bomb(300'000), MeshFormat::off); }, "OFF bomb");
}

// DEFECT (core/io/openmesh_formats.cpp, decode_openmesh / SoupImporter): OpenMesh's OFF and
// PLY readers trust the header counts: they reserve() for them and loop nF times without an
// EOF check (OFF), and resize the per-face index list to the declared corner count (PLY
// "property list uint int"). SoupImporter records every (empty or stale) face, and limits are
// checked only after OpenMesh returns. A 50-byte OFF claiming 4e9 faces loops 4e9 times and
// grows `offsets` to 32 GB; a face line "4000000000 ..." pushes 4e9 handles. Fix: override
// SoupImporter::reserve(nV, nE, nF) to call check_limits(nV, nF) and to refuse counts that the
// remaining bytes cannot hold (ASCII >= 2 bytes per vertex coordinate/index, binary >= 12 bytes
// per vertex), throwing from there (the exception propagates out of IOManager::read), and
// make add_face() throw once the recorded faces/corners exceed the limits or the byte bound.
TEST(HostileBomb, OffHeaderClaimingManyFacesRefusedBeforeAllocation) {
  AllocationScope scope;
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(off_face_count_bomb(20'000'000), MeshFormat::off, {.max_faces = 1000}); },
      {"OFF", "max_faces"});
  EXPECT_LT(scope.peak_bytes(), size_t{16} << 20);
}

std::string ply_corner_bomb(unsigned corners) {
  return "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n"
         "0 0 0\n1 0 0\n0 1 0\n" + std::to_string(corners) + " 0 1 2\n";
}

TEST(HostileBomb, PlyFaceClaimingManyCornersGivesTypedError) {
  succeeds_or_typed_error([&] { (void)io::decode_mesh(ply_corner_bomb(1'000'000), MeshFormat::ply); },
                          "PLY corner bomb");
}

TEST(HostileBomb, PlyFaceClaimingManyCornersRefusedBeforeAllocation) {
  AllocationScope scope;
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(ply_corner_bomb(5'000'000), MeshFormat::ply, {.max_faces = 1000}); },
      {"PLY"});
  EXPECT_LT(scope.peak_bytes(), size_t{16} << 20);
}

std::string stl_binary_count_bomb(uint32_t claimed) {
  std::string s(80, ' ');
  s.replace(0, 6, "binary");
  s.append(reinterpret_cast<const char*>(&claimed), 4);
  s.append(50, '\0');  // one (degenerate) triangle actually present
  return s;
}

TEST(HostileBomb, StlBinaryCountLargerThanTheFileGivesTypedError) {
  succeeds_or_typed_error(
      [&] { (void)io::decode_mesh(stl_binary_count_bomb(1'000'000), MeshFormat::stl); }, "STL bomb");
}

// DEFECT (core/io/openmesh_formats.cpp, is_binary_stl / decode_openmesh): a binary STL whose
// triangle count does not match its size is still handed to OpenMesh, which loops over the
// claimed count: 134 bytes claiming 2e7 triangles took 26 s (ASan build), 4294967295 hours
// (found by openmesh_fuzz as timeouts, also for ASCII STL not starting with "solid"). Fix:
// for binary STL require 84 + 50 * n == size (else InvalidInput "STL: header claims n
// triangles, file holds m") and check_limits(3n, n) before reading.
TEST(HostileBomb, StlBinaryCountLargerThanTheFileRefusedBeforeAllocation) {
  AllocationScope scope;
  const auto t0 = std::chrono::steady_clock::now();
  expect_throws<InvalidInput>(
      [&] { io::decode_mesh(stl_binary_count_bomb(20'000'000), MeshFormat::stl, {.max_faces = 1000}); },
      {"STL"});
  EXPECT_LT(scope.peak_bytes(), size_t{16} << 20);
  EXPECT_LT(seconds_since(t0), 1.0);
}


TEST(HostileBomb, PlyAndOffFaceWithTooManyCornersIsLimitExceeded) {
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(ply_corner_bomb(100), MeshFormat::ply, {.max_face_vertices = 10}); },
      {"PLY", "max_face_vertices"});
  std::string off = "OFF\n200 1 0\n";
  for (int i = 0; i < 200; ++i) off.append(std::to_string(i)).append(" 0 0\n");
  off += "200";
  for (int i = 0; i < 200; ++i) off.append(1, ' ').append(std::to_string(i));
  off += "\n";
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(off, MeshFormat::off, {.max_face_vertices = 10}); },
      {"OFF", "max_face_vertices"});
}

TEST(HostileBomb, ObjFaceOverMaxFaceVerticesNamesTheLine) {
  const std::string obj = kTri + "v 1 1 0\nf 1 2 4 3\n";
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(obj, MeshFormat::obj, {.max_face_vertices = 3}); },
      {"OBJ line 5", "4 vertices", "max_face_vertices"});
  EXPECT_EQ(io::decode_mesh(obj, MeshFormat::obj, {.max_face_vertices = 0}).n_faces(), 2u);
}

TEST(HostileBomb, StlBinaryCountLargerThanTheFileIsRefusedQuickly) {
  // 134 bytes claiming 4e9 triangles: OpenMesh loops over the claimed count (26 s for 2e7 in
  // the ASan build, i.e. hours for 4e9) unless the decoder checks 84 + 50 n == size first.
  const auto t0 = std::chrono::steady_clock::now();
  succeeds_or_typed_error(
      [&] { (void)io::decode_mesh(stl_binary_count_bomb(100'000), MeshFormat::stl); }, "STL bomb");
  EXPECT_LT(seconds_since(t0), 5.0);
}

std::string ply_vertex_count_bomb(unsigned claimed) {
  return "ply\nformat binary_little_endian 1.0\nelement vertex " + std::to_string(claimed) +
         "\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
         "property list uchar int vertex_indices\nend_header\n";
}

TEST(HostileBomb, PlyHeaderClaimingManyVerticesGivesTypedError) {
  succeeds_or_typed_error(
      [&] { (void)io::decode_mesh(ply_vertex_count_bomb(1'000'000), MeshFormat::ply); },
      "PLY vertex-count bomb");
}

// Same defect as the OFF bomb: OpenMesh reserve()s for the header's counts (vertices, 3x as many
// edges, faces) through SoupImporter before our limits are checked.
TEST(HostileBomb, PlyHeaderClaimingManyVerticesRefusedBeforeAllocation) {
  AllocationScope scope;
  expect_throws<LimitExceeded>(
      [&] { io::decode_mesh(ply_vertex_count_bomb(10'000'000), MeshFormat::ply, {.max_vertices = 1000}); },
      {"PLY", "max_vertices"});
  EXPECT_LT(scope.peak_bytes(), size_t{16} << 20);
}

}  // namespace
}  // namespace remesh::hostile

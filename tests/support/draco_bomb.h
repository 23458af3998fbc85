#pragma once
/// @file draco_bomb.h
/// TEST SUPPORT ONLY: Draco byte surgery for the decoder-bomb tests (hostile and reliability).

#include <gtest/gtest.h>

#include <cstdint>
#include <string>

#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"

namespace remesh::test_support {

/// Reads a Draco varint (LEB128) at s[pos], advancing pos.
inline uint64_t read_varint(const std::string& s, size_t& pos) {
  uint64_t v = 0;
  for (int shift = 0; pos < s.size(); shift += 7) {
    const auto b = static_cast<uint8_t>(s[pos++]);
    v |= uint64_t{b & 0x7Fu} << shift;
    if (!(b & 0x80)) break;
  }
  return v;
}
/// The Draco varint (LEB128) encoding of v.
inline std::string varint(uint64_t v) {
  std::string out;
  do {
    uint8_t b = v & 0x7F;
    v >>= 7;
    if (v) b |= 0x80;
    out += static_cast<char>(b);
  } while (v);
  return out;
}

/// An edgebreaker Draco file (bitstream 2.2) of an icosahedron whose header claims
/// `claimed_faces` faces and as many edgebreaker symbols (~180 bytes). Layout: "DRACO" 2 2 type
/// method flags(2), traverser byte, varints num_encoded_vertices and num_faces, one byte
/// num_attribute_data, varint num_encoded_symbols (Draco checks num_faces <= 4/3 symbols, but
/// allocates the corner table for num_faces before it reads any symbol). The layout
/// assumptions are checked (test failures).
inline std::string draco_face_bomb(uint32_t claimed_faces) {
  const std::string d = io::encode_mesh(shapes::icosphere(0), io::MeshFormat::draco);
  EXPECT_EQ(d.substr(0, 5), "DRACO");
  EXPECT_EQ(d[5], 2);
  EXPECT_EQ(d[6], 2);
  EXPECT_EQ(d[7], 1) << "triangular mesh";
  EXPECT_EQ(d[8], 1) << "edgebreaker";
  size_t pos = 12;
  (void)read_varint(d, pos);  // num_encoded_vertices
  const size_t faces_at = pos;
  EXPECT_EQ(read_varint(d, pos), 20u) << "layout assumption: num_faces follows";
  const char n_attribute_data = d[pos++];
  (void)read_varint(d, pos);  // num_encoded_symbols
  return d.substr(0, faces_at) + varint(claimed_faces) + n_attribute_data +
         varint(claimed_faces) + d.substr(pos);
}

}  // namespace remesh::test_support

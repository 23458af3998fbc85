// The size an upload declares (core/io/mesh_peek.h): the server's pre-queue check must count
// vertices as the decoder does, so that it refuses exactly the meshes the decoder would.
#include <gtest/gtest.h>

#include "core/io/mesh_io.h"
#include "core/io/mesh_peek.h"
#include "core/shapes/generators.h"
#include "core/util/errors.h"

namespace remesh::io {
namespace {

TEST(MeshPeek, ObjCountsVertexStatementsOnly) {
  EXPECT_EQ(declared_vertices("v 0 0 0\nvt 0 0\nvn 0 0 1\n  v\t1 0 0\n#v 2 0 0\nv 0 1 0", MeshFormat::obj),
            3);
  EXPECT_EQ(declared_vertices("", MeshFormat::obj), 0);
}

TEST(MeshPeek, PlyReadsTheHeaderOrGivesUp) {
  EXPECT_EQ(declared_vertices("ply\nformat ascii 1.0\nelement vertex 8\nproperty float x\n"
                              "end_header\n", MeshFormat::ply), 8);
  EXPECT_EQ(declared_vertices("ply\nelement vertex 8x\nend_header\n", MeshFormat::ply), std::nullopt);
  EXPECT_EQ(declared_vertices("ply\nelement vertex 8\n", MeshFormat::ply), std::nullopt);  // no end
  EXPECT_EQ(declared_vertices("anything", MeshFormat::draco), std::nullopt);
}

TEST(MeshPeek, RefusesExactlyWhatTheDecoderRefuses) {
  const TriMesh sphere = shapes::icosphere(2);  // 162 vertices
  for (const MeshFormat f : {MeshFormat::obj, MeshFormat::ply}) {
    const std::string bytes = encode_mesh(sphere, f);
    ASSERT_EQ(declared_vertices(bytes, f), 162) << format_name(f);
    for (const int64_t limit : {161, 162}) {
      DecodeOptions o;
      o.max_vertices = limit;
      bool peek_refused = false, decode_refused = false;
      try {
        check_declared_size(bytes, f, o);
      } catch (const LimitExceeded& e) {
        peek_refused = true;
        EXPECT_NE(std::string(e.what()).find("max_vertices"), std::string::npos) << e.what();
      }
      try {
        (void)decode_mesh(bytes, f, o);
      } catch (const LimitExceeded&) {
        decode_refused = true;
      }
      EXPECT_EQ(peek_refused, decode_refused) << format_name(f) << " limit " << limit;
      EXPECT_EQ(peek_refused, limit < 162);
    }
  }
}

TEST(MeshPeek, ScanInPiecesCountsAsTheWholeScan) {
  // Wherever an upload is cut into messages (inside `v`, between `v` and its blank, at a CR or
  // a newline, inside a PLY header), the scan of its pieces declares what the scan of the whole
  // does.
  const std::string obj = "v 0 0 0\r\nvt 0 0\n\n  v\t1 0 0\n#v 2 0 0\nvn 0 0 1\n\tv 0 1 0\nv\nf 1 2 3\nv";
  const std::string ply = encode_mesh(shapes::icosphere(0), MeshFormat::ply);
  for (const auto& [bytes, f] : {std::pair{obj, MeshFormat::obj}, std::pair{ply, MeshFormat::ply}}) {
    const auto whole = declared_vertices(bytes, f);
    ASSERT_TRUE(whole.has_value()) << format_name(f);
    for (size_t a = 0; a <= bytes.size(); ++a)
      for (size_t b = a; b <= bytes.size(); ++b) {
        DeclaredSizeScan scan(f);
        const std::string_view all(bytes);
        scan.feed(all.substr(0, a));
        scan.feed(all.substr(a, b - a));
        scan.feed(all.substr(b));
        ASSERT_EQ(scan.vertices(), whole) << format_name(f) << " cut at " << a << ", " << b;
      }
  }
  EXPECT_EQ(declared_vertices(obj, MeshFormat::obj), 3);
  EXPECT_EQ(DeclaredSizeScan(MeshFormat::draco).vertices(), std::nullopt);
}

TEST(MeshPeek, ScanByteByByteRefusesAsTheDecoder) {
  const std::string bytes = encode_mesh(shapes::icosphere(2), MeshFormat::obj);  // 162 vertices
  DeclaredSizeScan scan(MeshFormat::obj);
  for (const char c : bytes) scan.feed(std::string_view(&c, 1));
  EXPECT_EQ(scan.vertices(), 162);
  DecodeOptions o;
  o.max_vertices = 162;
  EXPECT_NO_THROW(scan.check(o));
  o.max_vertices = 161;
  try {
    scan.check(o);
    ADD_FAILURE() << "161 vertices allowed";
  } catch (const LimitExceeded& e) {
    EXPECT_NE(std::string(e.what()).find("max_vertices"), std::string::npos) << e.what();
  }
  o.max_vertices = 0;  // no limit
  EXPECT_NO_THROW(scan.check(o));
}

}  // namespace
}  // namespace remesh::io

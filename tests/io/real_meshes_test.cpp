// Every mesh of the shared real-data set loads; what each contains is documented here.
#include <gtest/gtest.h>

#include <string>

#include "core/io/mesh_io.h"
#include "core/mesh/validate.h"
#include "core/util/errors.h"

namespace remesh::io {
namespace {

struct RealMesh {
  const char* file;
  int64_t vertices;
  int64_t faces;  // triangles after fan triangulation
  int64_t polygons;
  int64_t isolated;
};

class RealMeshes : public ::testing::TestWithParam<RealMesh> {};

TEST_P(RealMeshes, LoadsAndSurvivesRoundTrips) {
  const auto& c = GetParam();
  const std::string path = std::string(REMESH_REAL_DATA) + "/" + c.file;
  DecodeReport r;
  const TriMesh m = read_mesh_file(path, {}, &r);
  EXPECT_EQ(static_cast<int64_t>(m.n_vertices()), c.vertices);
  EXPECT_EQ(static_cast<int64_t>(m.n_faces()), c.faces);
  EXPECT_EQ(r.polygons_triangulated, c.polygons);
  EXPECT_EQ(r.isolated_vertices, c.isolated);
  // OBJ write -> read is exact.
  const TriMesh again = decode_mesh(encode_mesh(m, MeshFormat::obj), MeshFormat::obj);
  ASSERT_EQ(again.n_vertices(), m.n_vertices());
  for (auto v : m.vertices()) ASSERT_EQ(again.point(v), m.point(v));
  // Draco (lossless, sequential keeps every face) decodes to the same counts.
  const TriMesh d = decode_mesh(
      encode_mesh(m, MeshFormat::draco, {.draco_compression_level = 10}), MeshFormat::draco);
  EXPECT_EQ(d.n_faces(), m.n_faces());
}

// Measured contents (see tests/data/README.md):
// * stanford-bunny: 1113 of its 35947 vertices are referenced by no face (kept, reported).
// * suzanne: 500 faces = 32 triangles + 468 quads -> 968 triangles; separate components.
//   Two quads (OBJ lines 1170 and 1171) share two edges around a valence-2 vertex (138), so the
//   plain fan from the first corner repeats a diagonal; the builder re-fans the second quad
//   from another corner and the mesh loads as a 2-manifold.
// * teapot: 3644 vertices, some exact duplicate positions (unwelded seams, kept as given, so
//   the surface has extra boundary there); all referenced.
INSTANTIATE_TEST_SUITE_P(
    SharedData, RealMeshes,
    ::testing::Values(RealMesh{"spot.obj", 2930, 5856, 0, 0},
                      RealMesh{"stanford-bunny.obj", 35947, 69451, 0, 1113},
                      RealMesh{"fandisk.obj", 6475, 12946, 0, 0},
                      RealMesh{"teapot.obj", 3644, 6320, 0, 0},
                      RealMesh{"suzanne.obj", 507, 968, 468, 0}),
    [](const auto& info) {
      std::string s = info.param.file;
      s = s.substr(0, s.find('.'));
      for (char& ch : s)
        if (ch == '-') ch = '_';
      return s;
    });

TEST(RealMeshes, TeapotIsRepairedOnDecodeAsJobsReadIt) {
  // As given, 38 vertices of the teapot have several fans (its unwelded seams); welding the
  // 403 coincident vertices closes the seams and leaves one vertex pinched, which is split.
  DecodeReport r;
  const TriMesh m = read_mesh_file(std::string(REMESH_REAL_DATA) + "/teapot.obj", {.repair = true},
                                   &r);
  EXPECT_EQ(m.n_faces(), 6320u);
  EXPECT_EQ(r.repair.vertices_welded, 403);
  EXPECT_EQ(r.repair.pinched_vertices_split, 1);
  EXPECT_EQ(r.repair.vertices_added, 1);
  EXPECT_EQ(r.repair.faces_detached, 0);
  const ValidationReport v = validate(m);
  EXPECT_TRUE(v.ok()) << v.summary();
  EXPECT_EQ(v.count(IssueKind::kNonManifoldVertex), 0u);
}

/// Half-edge invariants plus equality with the add_face construction (mesh_from_arrays).
::testing::AssertionResult same_as_add_face(const TriMesh& m) {
  const MeshArrays a = mesh_to_arrays(m);
  const TriMesh ref = mesh_from_arrays(a.points, a.faces);
  if (ref.n_edges() != m.n_edges() || ref.n_faces() != m.n_faces())
    return ::testing::AssertionFailure() << "edge/face counts differ";
  for (auto h : m.halfedges()) {
    if (m.prev_halfedge_handle(m.next_halfedge_handle(h)) != h)
      return ::testing::AssertionFailure() << "prev(next(h)) != h at " << h.idx();
    if (m.from_vertex_handle(m.next_halfedge_handle(h)) != m.to_vertex_handle(h))
      return ::testing::AssertionFailure() << "next does not continue at " << h.idx();
    if (m.face_handle(m.next_halfedge_handle(h)) != m.face_handle(h))
      return ::testing::AssertionFailure() << "face changes along next at " << h.idx();
  }
  for (auto v : m.vertices()) {
    const auto r = VertexHandle(v.idx());
    if (m.valence(v) != ref.valence(r) || m.is_boundary(v) != ref.is_boundary(r))
      return ::testing::AssertionFailure() << "vertex " << v.idx() << " differs";
    if (m.halfedge_handle(v).is_valid() &&
        m.from_vertex_handle(m.halfedge_handle(v)) != v)
      return ::testing::AssertionFailure() << "outgoing half-edge of " << v.idx();
  }
  return ::testing::AssertionSuccess();
}

TEST(MeshBuilder, BulkConstructionMatchesAddFace) {
  for (const char* f : {"spot.obj", "fandisk.obj", "teapot.obj", "stanford-bunny.obj",
                        "suzanne.obj"}) {
    const TriMesh m = read_mesh_file(std::string(REMESH_REAL_DATA) + "/" + f);
    EXPECT_TRUE(same_as_add_face(m)) << f;
  }
  // Open grid and two triangles touching at one vertex (two boundary fans: the add_face
  // fallback takes it).
  const std::string grid = "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nv 1 1 0\nv 2 1 0\n"
                           "f 1 2 5\nf 1 5 4\nf 2 3 6\nf 2 6 5\n";
  EXPECT_TRUE(same_as_add_face(decode_mesh(grid, MeshFormat::obj)));
  const std::string bowtie = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv -1 0 0\nv -1 -1 0\n"
                             "f 1 2 3\nf 1 4 5\n";
  const TriMesh b = decode_mesh(bowtie, MeshFormat::obj);
  EXPECT_EQ(b.n_faces(), 2u);
  EXPECT_TRUE(same_as_add_face(b));
}

}  // namespace
}  // namespace remesh::io

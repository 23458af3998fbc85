// TriMesh's constant-time move (tri_mesh.h): both meshes stay fully usable afterwards, with
// their elements, custom and status properties, and garbage collection; the source of a move
// construction is left empty (OpenMesh's own "move" copies and leaves it full); and its garbage
// collection, the library's algorithm compiled in tri_mesh.cpp. Its cost is measured in bench/,
// not here.
#include <gtest/gtest.h>

#include <type_traits>
#include <utility>
#include <vector>

#include "core/mesh/tri_mesh.h"
#include "core/mesh/validate.h"
#include "core/shapes/generators.h"

namespace remesh {
namespace {

TriMesh marked_icosphere(int level, OpenMesh::VPropHandleT<int>& tag) {
  TriMesh m = shapes::icosphere(level);
  m.add_property(tag, "test:tag");
  for (auto v : m.vertices()) m.property(tag, v) = v.idx() * 3;
  m.status(*m.edges_begin()).set_feature(true);
  return m;
}

TEST(MeshMove, MoveConstructionTakesEverythingAndLeavesAnEmptyMesh) {
  OpenMesh::VPropHandleT<int> tag;
  TriMesh a = marked_icosphere(2, tag);
  const size_t nv = a.n_vertices(), nf = a.n_faces();
  const Vec3 p5 = a.point(VertexHandle(5));
  TriMesh b(std::move(a));
  EXPECT_EQ(b.n_vertices(), nv);
  EXPECT_EQ(b.n_faces(), nf);
  EXPECT_EQ(b.point(VertexHandle(5)), p5);
  EXPECT_EQ(b.property(tag, VertexHandle(7)), 21);
  EXPECT_TRUE(b.status(*b.edges_begin()).feature());
  EXPECT_TRUE(validate(b).ok());
  EXPECT_EQ(a.n_vertices(), 0u);  // NOLINT(bugprone-use-after-move): the documented state
  // The emptied source is a working mesh.
  a.add_vertex(Vec3(0, 0, 0));
  a.add_vertex(Vec3(1, 0, 0));
  a.add_vertex(Vec3(0, 1, 0));
  EXPECT_TRUE(a.add_face(VertexHandle(0), VertexHandle(1), VertexHandle(2)).is_valid());
  EXPECT_EQ(a.n_faces(), 1u);
}

TEST(MeshMove, MoveAssignmentSwapsAndBothMeshesKeepWorking) {
  OpenMesh::VPropHandleT<int> tag;
  TriMesh a = marked_icosphere(1, tag);
  TriMesh b = shapes::icosphere(3);
  const size_t na = a.n_vertices(), nb = b.n_vertices();
  b = std::move(a);
  EXPECT_EQ(b.n_vertices(), na);
  EXPECT_EQ(a.n_vertices(), nb);  // NOLINT(bugprone-use-after-move): assignment swaps
  EXPECT_EQ(b.property(tag, VertexHandle(4)), 12);
  // Deleting and collecting on both, then copying: no stale state left behind.
  for (TriMesh* m : {&a, &b}) {
    m->delete_vertex(VertexHandle(0), true);
    m->garbage_collection();
    EXPECT_TRUE(validate(*m).ok());
    const TriMesh copy = *m;
    EXPECT_EQ(copy.n_faces(), m->n_faces());
  }
  std::vector<TriMesh> many;  // reallocation moves (noexcept) instead of copying
  for (int i = 0; i < 9; ++i) many.push_back(shapes::icosphere(1));
  for (const auto& m : many) EXPECT_TRUE(validate(m).ok());
  static_assert(std::is_nothrow_move_constructible_v<TriMesh>);
}

TEST(MeshMove, SwapExchangesStandardPropertiesAndTheirHandles) {
  // a has vertex and face normals (requested after a custom property, so its standard
  // handles differ from b's) and b has none: each keeps working with the other's set.
  OpenMesh::VPropHandleT<int> tag;
  TriMesh a = marked_icosphere(1, tag);
  a.request_vertex_normals();
  a.request_face_normals();
  a.update_normals();
  TriMesh b = shapes::icosphere(2);
  const size_t na = a.n_vertices(), nb = b.n_vertices();
  a.swap(b);
  EXPECT_EQ(a.n_vertices(), nb);
  EXPECT_EQ(b.n_vertices(), na);
  EXPECT_FALSE(a.has_vertex_normals());
  EXPECT_TRUE(b.has_vertex_normals());
  EXPECT_TRUE(b.has_face_normals());
  EXPECT_NEAR(b.normal(VertexHandle(3)).dot(b.point(VertexHandle(3)).normalized()), 1, 1e-2);
  EXPECT_EQ(b.property(tag, VertexHandle(4)), 12);
  b.release_vertex_normals();
  b.release_face_normals();
  EXPECT_FALSE(b.has_vertex_normals());
  a.request_face_normals();
  a.request_vertex_normals();
  a.update_normals();
  EXPECT_TRUE(a.has_vertex_normals());
  EXPECT_NEAR(a.normal(VertexHandle(3)).dot(a.point(VertexHandle(3)).normalized()), 1, 1e-2);
  a.swap(a);  // self-swap: nothing changes
  EXPECT_EQ(a.n_vertices(), nb);
  EXPECT_TRUE(validate(a).ok());
  EXPECT_TRUE(validate(b).ok());
}

// TriMesh::garbage_collection (OpenMesh's algorithm, instantiated in tri_mesh.cpp) leaves the
// mesh exactly as the library's own does: the same elements in the same order, connectivity,
// status bits and custom properties, after vertices, edges (collapses) and faces were deleted.
TEST(MeshGarbage, SameResultAsTheLibrarysCollection) {
  OpenMesh::VPropHandleT<int> tag;
  TriMesh ours = marked_icosphere(3, tag);
  ours.delete_vertex(VertexHandle(3), true);
  ours.delete_face(FaceHandle(100), true);
  int collapsed = 0;
  for (auto h : ours.halfedges())
    if (!ours.status(h).deleted() && h.idx() % 37 == 0 && ours.is_collapse_ok(h)) {
      ours.collapse(h);
      ++collapsed;
    }
  ASSERT_GT(collapsed, 5);
  TriMesh library = ours;
  ours.garbage_collection();
  static_cast<TriMesh::Base&>(library).garbage_collection();
  ASSERT_EQ(ours.n_vertices(), library.n_vertices());
  ASSERT_EQ(ours.n_edges(), library.n_edges());
  ASSERT_EQ(ours.n_faces(), library.n_faces());
  EXPECT_TRUE(validate(ours).ok());
  for (auto v : ours.vertices()) {
    EXPECT_EQ(ours.point(v), library.point(v));
    EXPECT_EQ(ours.property(tag, v), library.property(tag, v));
    EXPECT_EQ(ours.halfedge_handle(v), library.halfedge_handle(v));
  }
  for (auto h : ours.halfedges()) {
    EXPECT_EQ(ours.to_vertex_handle(h), library.to_vertex_handle(h));
    EXPECT_EQ(ours.next_halfedge_handle(h), library.next_halfedge_handle(h));
    EXPECT_EQ(ours.face_handle(h), library.face_handle(h));
  }
  for (auto e : ours.edges()) EXPECT_EQ(ours.status(e).bits(), library.status(e).bits());
  for (auto f : ours.faces()) EXPECT_EQ(ours.halfedge_handle(f), library.halfedge_handle(f));
}

}  // namespace
}  // namespace remesh

#pragma once
/// @file tri_mesh.h
/// The project's one mesh type: an OpenMesh array-kernel triangle mesh whose points and
/// normals are Eigen::Vector3d, so geometry code uses mesh points as Eigen vectors directly.

#include <array>
#include <vector>

// Order matters: OpenMesh's vector_traits must be declared before its Eigen specialization,
// and IO headers (when used) must come before the mesh kernel (core/io does that).
#include <OpenMesh/Core/Utils/vector_traits.hh>
#include <OpenMesh/Core/Geometry/EigenVectorT.hh>
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace remesh {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = Eigen::Vector3d;
  using Normal = Eigen::Vector3d;
  using TexCoord2D = Eigen::Vector2d;
  using Color = OpenMesh::Vec4f;  ///< RGBA in [0, 1] (core/mesh/attributes.h)
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
};

/// OpenMesh's array-kernel triangle mesh with a constant-time move.
/// OpenMesh 9 declares no move constructor or move assignment (nor a swap), so std::move of
/// its meshes copies every element and property: 0.58 s for a 1M-vertex mesh, and a job went
/// through four such copies between reading the file and writing the result. Every data
/// member of the kernel is a std::vector, a property container (a vector of owned pointers),
/// a property handle or a counter, and none points into the mesh object itself, so swap()
/// exchanges them member by member (std::swap of each; tri_mesh.cpp lists them and fails to
/// compile if OpenMesh's layout gains one). mesh_test's MeshMove tests check that both meshes
/// stay fully usable, properties, status bits and garbage collection included;
/// bench/mesh_bench.cpp times it. Moving leaves the source an empty mesh (construction) or the
/// target's old contents (assignment, a swap).
class TriMesh : public OpenMesh::TriMesh_ArrayKernelT<MeshTraits> {
 public:
  using Base = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
  TriMesh() = default;
  TriMesh(const TriMesh&) = default;
  TriMesh& operator=(const TriMesh&) = default;
  TriMesh(TriMesh&& other) noexcept : TriMesh() { swap(other); }
  TriMesh& operator=(TriMesh&& other) noexcept {
    swap(other);
    return *this;
  }
  ~TriMesh() = default;
  /// Exchanges the contents of two meshes in constant time.
  void swap(TriMesh& other) noexcept;
  /// OpenMesh's garbage collection (the same element order), compiled here. The packaged
  /// library is built with its assertions on, and its own copy checks the type name of the
  /// status property (two std::strings) at every element it looks at: 128 of the 1,939
  /// samples of the 100k sphere adapt job, all on one thread (3.5 -> 3.2 s). bench/mesh_bench,
  /// after every 10th edge of a lat-long sphere collapsed: 100k vertices 22.6 -> 3.8 ms, 1M
  /// 230 -> 117 ms. Hides the base class's.
  void garbage_collection(bool vertices = true, bool edges = true, bool faces = true);
};
using Vec3 = Eigen::Vector3d;
using VertexHandle = OpenMesh::VertexHandle;
using FaceHandle = OpenMesh::FaceHandle;
using EdgeHandle = OpenMesh::EdgeHandle;
using HalfedgeHandle = OpenMesh::HalfedgeHandle;

/// Builds a mesh from plain arrays. Faces are index triples (counter-clockwise = outward).
/// @throws InvalidInput if an index is out of range or a face cannot be added as a 2-manifold
///         (the message names the face index).
TriMesh mesh_from_arrays(const std::vector<Vec3>& points,
                         const std::vector<std::array<int, 3>>& faces);

/// Plain arrays of a mesh (vertex order = handle index).
struct MeshArrays {
  std::vector<Vec3> points;
  std::vector<std::array<int, 3>> faces;
};
MeshArrays mesh_to_arrays(const TriMesh& mesh);

}  // namespace remesh

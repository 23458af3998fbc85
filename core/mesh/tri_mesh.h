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
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
};

using TriMesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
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

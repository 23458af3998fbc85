#include "core/mesh/tri_mesh.h"

#include <array>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/util/errors.h"

namespace remesh {
namespace {

// TriMesh::swap exchanges the data members of OpenMesh's kernel one by one. They are private
// to OpenMesh's classes; their names are reached through explicit instantiations of
// MemberList, the one place where C++ does not check access ([temp.spec.general]/6): each
// instantiation defines the friend `members(Tag)`, which returns the member pointers.
template <class Tag, auto... Members>
struct MemberList {
  friend constexpr auto members(Tag) { return std::make_tuple(Members...); }
};

using OpenMesh::ArrayKernel;
using OpenMesh::BaseKernel;
using OpenMesh::PolyConnectivity;
using OpenMesh::PropertyContainer;
using AttribKernel = OpenMesh::TriMesh_ArrayKernel_GeneratorT<MeshTraits>::AttribKernel;

struct PropertyContainerMembers {
  friend constexpr auto members(PropertyContainerMembers);
};
struct BaseKernelMembers {
  friend constexpr auto members(BaseKernelMembers);
};
struct ArrayKernelMembers {
  friend constexpr auto members(ArrayKernelMembers);
};
struct PolyConnectivityMembers {
  friend constexpr auto members(PolyConnectivityMembers);
};
struct AttribKernelMembers {
  friend constexpr auto members(AttribKernelMembers);
};

// The data members of OpenMesh 9.0's TriMesh_ArrayKernelT, base classes first.
template struct MemberList<PropertyContainerMembers, &PropertyContainer::properties_>;
template struct MemberList<BaseKernelMembers, &BaseKernel::vprops_, &BaseKernel::hprops_,
                           &BaseKernel::eprops_, &BaseKernel::fprops_, &BaseKernel::mprops_>;
template struct MemberList<
    ArrayKernelMembers, &ArrayKernel::vertex_status_, &ArrayKernel::halfedge_status_,
    &ArrayKernel::edge_status_, &ArrayKernel::face_status_, &ArrayKernel::refcount_vstatus_,
    &ArrayKernel::refcount_hstatus_, &ArrayKernel::refcount_estatus_,
    &ArrayKernel::refcount_fstatus_, &ArrayKernel::vertices_, &ArrayKernel::edges_,
    &ArrayKernel::faces_, &ArrayKernel::halfedge_bit_masks_, &ArrayKernel::edge_bit_masks_,
    &ArrayKernel::vertex_bit_masks_, &ArrayKernel::face_bit_masks_>;
template struct MemberList<PolyConnectivityMembers, &PolyConnectivity::edgeData_,
                           &PolyConnectivity::next_cache_>;
template struct MemberList<
    AttribKernelMembers, &AttribKernel::points_, &AttribKernel::vertex_normals_,
    &AttribKernel::vertex_colors_, &AttribKernel::vertex_texcoords1D_,
    &AttribKernel::vertex_texcoords2D_, &AttribKernel::vertex_texcoords3D_,
    &AttribKernel::halfedge_texcoords1D_, &AttribKernel::halfedge_texcoords2D_,
    &AttribKernel::halfedge_texcoords3D_, &AttribKernel::halfedge_normals_,
    &AttribKernel::halfedge_colors_, &AttribKernel::edge_colors_, &AttribKernel::face_normals_,
    &AttribKernel::face_colors_, &AttribKernel::face_texture_index_, &AttribKernel::data_vpph_,
    &AttribKernel::data_hpph_, &AttribKernel::data_epph_, &AttribKernel::data_fpph_,
    &AttribKernel::refcount_vnormals_, &AttribKernel::refcount_vcolors_,
    &AttribKernel::refcount_vtexcoords1D_, &AttribKernel::refcount_vtexcoords2D_,
    &AttribKernel::refcount_vtexcoords3D_, &AttribKernel::refcount_htexcoords1D_,
    &AttribKernel::refcount_htexcoords2D_, &AttribKernel::refcount_htexcoords3D_,
    &AttribKernel::refcount_henormals_, &AttribKernel::refcount_hecolors_,
    &AttribKernel::refcount_ecolors_, &AttribKernel::refcount_fnormals_,
    &AttribKernel::refcount_fcolors_, &AttribKernel::refcount_ftextureIndex_>;

template <class Tag>
constexpr size_t n_members = std::tuple_size_v<decltype(members(Tag{}))>;

// The same members by kind, in declaration order (vtable pointers included): if OpenMesh adds
// a data member, the sizes differ and the list above must be completed.
struct KernelLayout {
  struct Properties {
    virtual ~Properties() = default;
    std::vector<void*> properties;
  };
  virtual ~KernelLayout() = default;
  Properties containers[n_members<BaseKernelMembers>];
  int status_handles[4];
  unsigned status_refcounts[4];
  std::vector<int> kernel_vectors[7 + n_members<PolyConnectivityMembers>];
  int attribute_handles[19];
  unsigned attribute_refcounts[14];
};
static_assert(n_members<PropertyContainerMembers> == 1);
static_assert(n_members<ArrayKernelMembers> == 4 + 4 + 7);  // status handles, counts, vectors
static_assert(n_members<AttribKernelMembers> == 19 + 14);   // property handles, counts
static_assert(sizeof(PropertyContainer) == sizeof(KernelLayout::Properties),
              "OpenMesh's PropertyContainer has members that TriMesh::swap does not know");
static_assert(sizeof(TriMesh) == sizeof(TriMesh::Base), "TriMesh must add no data members");
static_assert(sizeof(TriMesh::Base) == sizeof(KernelLayout),
              "OpenMesh's mesh kernel has members that TriMesh::swap does not know");

template <class Tag, class T>
void swap_members(T& a, T& b) noexcept;

template <class M>
void swap_member(M& x, M& y) noexcept {
  if constexpr (std::is_same_v<M, PropertyContainer>) {
    swap_members<PropertyContainerMembers>(x, y);  // its properties, not its vtable pointer
  } else {
    static_assert(std::is_nothrow_swappable_v<M>);
    std::swap(x, y);  // std::vector (its buffer), property handles, counters
  }
}

template <class Tag, class T>
void swap_members(T& a, T& b) noexcept {
  std::apply([&](auto... m) { (swap_member(a.*m, b.*m), ...); }, members(Tag{}));
}

}  // namespace

void TriMesh::swap(TriMesh& other) noexcept {
  if (this == &other) return;
  swap_members<BaseKernelMembers>(*this, other);
  swap_members<ArrayKernelMembers>(*this, other);
  swap_members<PolyConnectivityMembers>(*this, other);
  swap_members<AttribKernelMembers>(*this, other);
}

TriMesh mesh_from_arrays(const std::vector<Vec3>& points,
                         const std::vector<std::array<int, 3>>& faces) {
  TriMesh mesh;
  mesh.reserve(points.size(), faces.size() * 3 / 2, faces.size());
  for (const auto& p : points) mesh.add_vertex(p);
  const int n = static_cast<int>(points.size());
  for (size_t f = 0; f < faces.size(); ++f) {
    const auto& t = faces[f];
    for (int i : t)
      if (i < 0 || i >= n)
        throw InvalidInput("face " + std::to_string(f) + ": vertex index " + std::to_string(i) +
                           " out of range [0, " + std::to_string(n) + ")");
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2])
      throw InvalidInput("face " + std::to_string(f) + ": repeated vertex index");
    const auto fh = mesh.add_face(VertexHandle(t[0]), VertexHandle(t[1]), VertexHandle(t[2]));
    if (!fh.is_valid())
      throw TopologyError("face " + std::to_string(f) + " (" + std::to_string(t[0]) + ", " +
                          std::to_string(t[1]) + ", " + std::to_string(t[2]) +
                          "): not representable as a 2-manifold (non-manifold edge or vertex, "
                          "duplicate face or inconsistent orientation)");
  }
  return mesh;
}

MeshArrays mesh_to_arrays(const TriMesh& mesh) {
  MeshArrays a;
  a.points.reserve(mesh.n_vertices());
  for (auto v : mesh.vertices()) a.points.push_back(mesh.point(v));
  a.faces.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int i = 0;
    for (auto v : mesh.fv_range(f)) t[i++] = v.idx();
    a.faces.push_back(t);
  }
  return a;
}

void TriMesh::garbage_collection(bool vertices, bool edges, bool faces) {
  // Handle lists of a type of our own (no handle to update): the kernel's template is
  // instantiated in this file, not taken from the library.
  std::array<VertexHandle*, 0> vh;
  std::array<HalfedgeHandle*, 0> hh;
  std::array<FaceHandle*, 0> fh;
  Base::garbage_collection(vh, hh, fh, vertices, edges, faces);
}

}  // namespace remesh

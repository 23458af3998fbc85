#include "tests/fuzz/fuzz_common.h"

#include <string>

namespace remesh::fuzz {

void check_decoded(const TriMesh& mesh) {
  if (mesh.n_faces() == 0) die("decode", "succeeded with 0 faces");
  for (auto v : mesh.vertices())
    if (!mesh.point(v).allFinite()) die("decode", "non-finite point in a decoded mesh");
  for (auto f : mesh.faces())
    if (mesh.valence(f) != 3) die("decode", "non-triangle face");
  if (mesh.has_face_status())
    for (auto f : mesh.all_faces())
      if (mesh.status(f).deleted()) die("decode", "decoded mesh has deleted faces");
  // Round trip through OBJ (exact): same counts, no exception.
  const std::string obj = io::encode_mesh(mesh, io::MeshFormat::obj);
  const TriMesh back = io::decode_mesh(obj, io::MeshFormat::obj);
  if (back.n_vertices() != mesh.n_vertices() || back.n_faces() != mesh.n_faces())
    die("decode", "OBJ round trip changed the vertex/face counts");
}

}  // namespace remesh::fuzz

// Corner UVs (UV seams), face groups and the material library through the OBJ reader and
// writer.
#include <gtest/gtest.h>

#include <array>
#include <fstream>
#include <set>
#include <utility>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/mesh/attributes.h"

namespace remesh::io {
namespace {

using V2 = Eigen::Vector2d;

// Blender's default cube as its OBJ exporter writes it: 8 positions, 14 vt (the cross-shaped
// UV layout, so most vertices are on a seam), one normal per face, one material.
const std::array<Vec3, 8> kCubeV = {Vec3(1, 1, -1), Vec3(1, -1, -1), Vec3(1, 1, 1),
                                    Vec3(1, -1, 1), Vec3(-1, 1, -1), Vec3(-1, -1, -1),
                                    Vec3(-1, 1, 1), Vec3(-1, -1, 1)};
const std::array<V2, 14> kCubeVt = {
    V2(0.625, 0.5), V2(0.875, 0.5), V2(0.875, 0.75), V2(0.625, 0.75), V2(0.375, 0.75),
    V2(0.625, 1),   V2(0.375, 1),   V2(0.375, 0),    V2(0.625, 0),    V2(0.625, 0.25),
    V2(0.375, 0.25), V2(0.125, 0.5), V2(0.375, 0.5), V2(0.125, 0.75)};
// Quads as (v, vt) pairs, 1-based, and the material of each ('A' or 'B'; none for 0).
struct Quad {
  std::array<std::array<int, 2>, 4> c;
  char material;
};
const std::array<Quad, 6> kCubeQuads = {{{{{{1, 1}, {5, 2}, {7, 3}, {3, 4}}}, 0},
                                         {{{{4, 5}, {3, 4}, {7, 6}, {8, 7}}}, 'A'},
                                         {{{{8, 8}, {7, 9}, {5, 10}, {6, 11}}}, 'A'},
                                         {{{{6, 12}, {2, 13}, {4, 5}, {8, 14}}}, 'B'},
                                         {{{{2, 13}, {1, 1}, {3, 4}, {4, 5}}}, 'A'},
                                         {{{{6, 11}, {5, 10}, {1, 1}, {2, 13}}}, 0}}};

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

/// The cube as an OBJ. with_materials: `mtllib cube.mtl` and usemtl per kCubeQuads (a bare
/// `usemtl` for faces of none after the first group); extra: appended statements.
std::string cube_obj(bool with_materials, const std::string& extra = "") {
  std::string s = "# Blender v2.90.0 OBJ File: ''\n";
  if (with_materials) s += "mtllib cube.mtl\n";
  s += "o Cube\n";
  for (const Vec3& v : kCubeV)
    s += "v " + number(v[0]) + ".000000 " + number(v[1]) + ".000000 " + number(v[2]) + ".000000\n";
  for (const V2& t : kCubeVt) s += "vt " + number(t[0]) + " " + number(t[1]) + "\n";
  s += "vn 0 1 0\nvn 0 0 1\nvn -1 0 0\nvn 0 -1 0\nvn 1 0 0\nvn 0 0 -1\n";
  char material = 0;
  for (size_t q = 0; q < kCubeQuads.size(); ++q) {
    if (with_materials && kCubeQuads[q].material != material) {
      material = kCubeQuads[q].material;
      s += material ? std::string("usemtl ") + material + "\n" : "usemtl\n";
    }
    s += "s off\nf";
    for (const auto& c : kCubeQuads[q].c)
      (((s += ' ') += std::to_string(c[0]) + '/') += std::to_string(c[1]) + '/') += std::to_string(q + 1);
    s += "\n";
  }
  return s + extra;
}

/// The triangle of the cube (its fan triangulation) with the positions of face f of m, or -1.
int cube_triangle(const TriMesh& m, FaceHandle f, std::array<int, 3>* corner_of) {
  for (int t = 0; t < 12; ++t) {
    const Quad& q = kCubeQuads[static_cast<size_t>(t / 2)];
    const std::array<int, 3> corners = {0, 1 + t % 2, 2 + t % 2};
    int i = 0, found = 0;
    for (auto v : m.fv_range(f)) {
      for (int k = 0; k < 3; ++k)
        if (kCubeV[static_cast<size_t>(q.c[static_cast<size_t>(corners[static_cast<size_t>(k)])][0] - 1)] == m.point(v)) {
          (*corner_of)[static_cast<size_t>(i)] = corners[static_cast<size_t>(k)];
          ++found;
        }
      ++i;
    }
    if (found == 3) return t;
  }
  return -1;
}

/// Every face of m is a triangle of the cube and has its corners' UVs (and, when groups,
/// its material: A = group of name "A", none = -1).
void expect_cube_uvs(const TriMesh& m, bool groups) {
  ASSERT_TRUE(has_corner_uvs(m));
  EXPECT_FALSE(m.has_vertex_texcoords2D());
  const auto uv = corner_uvs(m);
  const auto g = face_groups(m);
  const auto lib = material_library(m);
  ASSERT_EQ(has_face_groups(m), groups);
  for (auto f : m.faces()) {
    std::array<int, 3> corner{};
    const int t = cube_triangle(m, f, &corner);
    ASSERT_GE(t, 0) << "face " << f.idx();
    const Quad& q = kCubeQuads[static_cast<size_t>(t / 2)];
    for (size_t i = 0; i < 3; ++i)
      EXPECT_EQ(uv[static_cast<size_t>(f.idx())][i],
                kCubeVt[static_cast<size_t>(q.c[static_cast<size_t>(corner[i])][1] - 1)])
          << "face " << f.idx() << " corner " << i;
    if (!groups) continue;
    const int gi = g[static_cast<size_t>(f.idx())];
    if (!q.material) {
      EXPECT_EQ(gi, -1) << "face " << f.idx();
    } else {
      ASSERT_TRUE(lib && gi >= 0 && gi < static_cast<int>(lib->names.size())) << "face " << f.idx();
      EXPECT_EQ(lib->names[static_cast<size_t>(gi)], std::string(1, q.material));
    }
  }
}

TEST(ObjMaterials, BlenderCubeSeamsAreReadAsCornerUvs) {
  DecodeReport r;
  const TriMesh m = decode_mesh(cube_obj(false), MeshFormat::obj, {}, &r);
  ASSERT_EQ(m.n_faces(), 12u);
  ASSERT_EQ(m.n_vertices(), 8u);
  expect_cube_uvs(m, false);
  EXPECT_EQ(material_library(m), nullptr);
  // The normals are per face (creases): dropped with the one warning.
  EXPECT_FALSE(m.has_vertex_normals());
  ASSERT_EQ(r.warnings.size(), 1u);
  EXPECT_NE(r.warnings[0].find("normal creases"), std::string::npos) << r.warnings[0];
  // Face 0 is the first quad's first fan triangle, corners 1 5 7 / vt 1 2 3.
  EXPECT_EQ(corner_uvs(m)[0], (std::array<V2, 3>{kCubeVt[0], kCubeVt[1], kCubeVt[2]}));
}

TEST(ObjMaterials, UsemtlGroupsAndMtllibAreRead) {
  const TriMesh m = decode_mesh(cube_obj(true), MeshFormat::obj);
  expect_cube_uvs(m, true);
  const auto lib = material_library(m);
  ASSERT_TRUE(lib);
  EXPECT_EQ(lib->names, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(lib->obj_mtllib, "cube.mtl");
  EXPECT_EQ(face_groups(m), (std::vector<int>{-1, -1, 0, 0, 0, 0, 1, 1, 0, 0, -1, -1}));
  // mtllib alone gives a library without names and no groups; neither, no library.
  const TriMesh only_lib =
      decode_mesh("mtllib a b.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", MeshFormat::obj);
  ASSERT_TRUE(material_library(only_lib));
  EXPECT_EQ(material_library(only_lib)->obj_mtllib, "a b.mtl");
  EXPECT_TRUE(material_library(only_lib)->names.empty());
  EXPECT_FALSE(has_face_groups(only_lib));
  const TriMesh none = decode_mesh("v 0 0 0\nv 1 0 0\nv 0 1 0\nusemtlx a\nf 1 2 3\n", MeshFormat::obj);
  EXPECT_EQ(material_library(none), nullptr);
  EXPECT_FALSE(has_face_groups(none));
}

/// a and b have the same positions, faces, corner UVs, groups and library, bit for bit.
void expect_same_materials(const TriMesh& a, const TriMesh& b) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(v));
  for (auto f : a.faces()) {
    auto ia = a.fv_range(f).begin();
    for (auto vb : b.fv_range(FaceHandle(f.idx()))) EXPECT_EQ((*ia++).idx(), vb.idx());
  }
  const auto ua = corner_uvs(a), ub = corner_uvs(b);
  ASSERT_EQ(ua.size(), ub.size());
  for (size_t f = 0; f < ua.size(); ++f)
    for (size_t i = 0; i < 3; ++i)
      EXPECT_TRUE(ua[f][i][0] == ub[f][i][0] && ua[f][i][1] == ub[f][i][1]) << f << " " << i;
  EXPECT_EQ(face_groups(a), face_groups(b));
  const auto la = material_library(a), lb = material_library(b);
  ASSERT_EQ(!la, !lb);
  if (la) {
    EXPECT_EQ(la->names, lb->names);
    EXPECT_EQ(la->obj_mtllib, lb->obj_mtllib);
  }
}

TEST(ObjMaterials, CornerUvsGroupsAndLibraryRoundTripBitExactly) {
  for (bool materials : {false, true}) {
    const TriMesh m = decode_mesh(cube_obj(materials), MeshFormat::obj);
    const std::string obj = encode_mesh(m, MeshFormat::obj);
    EXPECT_EQ(obj.find("mtllib cube.mtl\n") == 0, materials) << obj;
    const TriMesh back = decode_mesh(obj, MeshFormat::obj);
    expect_same_materials(m, back);
    expect_cube_uvs(back, materials);
  }
  // Corner UVs that need all 17 digits, every corner its own value, and groups in runs with
  // faces of none between them and names with a space.
  TriMesh s = decode_mesh(cube_obj(false), MeshFormat::obj);
  std::vector<std::array<V2, 3>> uv(s.n_faces());
  std::vector<int> g(s.n_faces());
  for (size_t f = 0; f < uv.size(); ++f) {
    for (size_t i = 0; i < 3; ++i) uv[f][i] = V2(0.1 + 1.0 / double(3 * f + i + 3), -1.0 / double(f + 7 * i + 1));
    g[f] = f < 3 ? 0 : f < 5 ? -1 : f < 9 ? 1 : 0;
  }
  set_corner_uvs(s, uv);
  set_face_groups(s, g);
  auto lib = std::make_shared<MaterialLibrary>();
  lib->names = {"first mat", "second"};
  lib->obj_mtllib = "x.mtl";
  set_material_library(s, lib);
  const std::string obj = encode_mesh(s, MeshFormat::obj);
  EXPECT_NE(obj.find("usemtl first mat\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("usemtl\n"), std::string::npos) << obj;
  expect_same_materials(s, decode_mesh(obj, MeshFormat::obj));
}

TEST(ObjMaterials, RepairKeepsCornerUvsAndGroupsOnTheirFaces) {
  // An unreferenced vertex first (repair removes it, renumbering the others), a duplicate of
  // a face at the end, with other UVs and group B (repair drops one of the two): the UVs and
  // groups stay with their faces' corners.
  std::string obj = cube_obj(true, "usemtl B\nf 1/5 5/5 7/5\n");
  obj.insert(obj.find("\nv ") + 1, "v 9 9 9\n");
  // Shift every vertex index of the face lines by one (the new first vertex).
  std::string shifted;
  std::istringstream in(obj);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("f ", 0) == 0) {
      std::istringstream toks(line.substr(2));
      std::string out = "f";
      for (std::string t; toks >> t;) {
        const size_t slash = t.find('/');
        ((out += ' ') += std::to_string(std::stoi(t.substr(0, slash)) + 1)) += t.substr(slash);
      }
      line = out;
    }
    shifted += line + "\n";
  }
  DecodeReport r;
  const TriMesh m = decode_mesh(shifted, MeshFormat::obj, {.repair = true}, &r);
  EXPECT_EQ(m.n_vertices(), 8u);
  EXPECT_EQ(m.n_faces(), 12u);
  // The duplicate face (first fan triangle of quad 0, UVs all vt 5, group B) or the original
  // is kept; every other face must match the cube exactly.
  ASSERT_TRUE(has_corner_uvs(m));
  const auto uv = corner_uvs(m);
  const auto g = face_groups(m);
  const auto lib = material_library(m);
  ASSERT_TRUE(lib);
  int duplicates_kept = 0;
  for (auto f : m.faces()) {
    std::array<int, 3> corner{};
    const int t = cube_triangle(m, f, &corner);
    ASSERT_GE(t, 0);
    const auto& u = uv[static_cast<size_t>(f.idx())];
    if (t == 0 && u[0] == kCubeVt[4] && u[1] == kCubeVt[4]) {
      ++duplicates_kept;
      EXPECT_EQ(lib->names[static_cast<size_t>(g[static_cast<size_t>(f.idx())])], "B");
      continue;
    }
    const Quad& q = kCubeQuads[static_cast<size_t>(t / 2)];
    for (size_t i = 0; i < 3; ++i)
      EXPECT_EQ(u[i], kCubeVt[static_cast<size_t>(q.c[static_cast<size_t>(corner[i])][1] - 1)])
          << "face " << f.idx();
  }
  EXPECT_LE(duplicates_kept, 1);
}

TEST(ObjMaterials, SpotIsReadWithCornerUvs) {
  std::ifstream in(std::string(REMESH_REAL_DATA) + "/spot.obj", std::ios::binary);
  ASSERT_TRUE(in);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  // The file's vt values, read here line by line (4 of its 3,225 lie up to 0.053 outside
  // [0, 1]).
  std::set<std::pair<double, double>> vts;
  std::istringstream lines(bytes);
  for (std::string line; std::getline(lines, line);)
    if (line.rfind("vt ", 0) == 0) {
      std::istringstream t(line.substr(3));
      double u = 0, v = 0;
      t >> u >> v;
      vts.emplace(u, v);
    }
  ASSERT_GT(vts.size(), 3000u);
  DecodeReport r;
  const TriMesh m = decode_mesh(bytes, MeshFormat::obj, {}, &r);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  ASSERT_EQ(m.n_faces(), 5856u);
  ASSERT_TRUE(has_corner_uvs(m));
  EXPECT_FALSE(m.has_vertex_texcoords2D());
  int outside = 0;
  for (const auto& face : corner_uvs(m))
    for (const V2& t : face) {
      EXPECT_TRUE(vts.count({t[0], t[1]})) << t.transpose();
      EXPECT_TRUE(t[0] >= -0.06 && t[0] <= 1 && t[1] >= 0 && t[1] <= 1.001) << t.transpose();
      outside += t[0] < 0 || t[0] > 1 || t[1] < 0 || t[1] > 1;
    }
  EXPECT_LT(outside, 30);
  EXPECT_GT(attribute_border_edges(m).size(), 0u);  // the seams
  // And through the writer: the same corner UVs.
  const TriMesh back = decode_mesh(encode_mesh(m, MeshFormat::obj), MeshFormat::obj);
  EXPECT_EQ(corner_uvs(back), corner_uvs(m));
}

}  // namespace
}  // namespace remesh::io

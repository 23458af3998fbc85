// Writes the seed corpora of the fuzz targets: small generated meshes and trimmed real meshes
// in every format, plus a few hand-written edge cases. Usage: fuzz_seed OUT_DIR [REAL_DIR]
// Creates OUT_DIR/{obj,draco,glb,openmesh,job_options,pipeline}/ (openmesh seeds carry the format
// selector byte of openmesh_fuzz: 0 = PLY, 1 = OFF, 2 = STL; glb holds our GLBs and the files
// of REAL_DIR/gltf), and OUT_DIR/job_spec/ (serialized RemeshRequest/RemeshEvent messages) when
// built with the protos (REMESH_FUZZ_PROTO).
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"
#if REMESH_FUZZ_PROTO
#include "remesh/v1/remesh.pb.h"
#endif

namespace fs = std::filesystem;
using namespace remesh;

namespace {

void put(const fs::path& dir, const std::string& name, const std::string& bytes) {
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
}

/// The first n_faces faces of a mesh (file order) with the vertices they use, as a TriMesh.
TriMesh trim(const TriMesh& mesh, size_t n_faces) {
  TriMesh out;
  std::vector<int> map(mesh.n_vertices(), -1);
  size_t k = 0;
  for (auto f : mesh.faces()) {
    if (k++ == n_faces) break;
    std::vector<VertexHandle> vs;
    for (auto v : mesh.fv_range(f)) {
      if (map[v.idx()] < 0) map[v.idx()] = out.add_vertex(mesh.point(v)).idx();
      vs.push_back(VertexHandle(map[v.idx()]));
    }
    out.add_face(vs);
  }
  return out;
}

void all_formats(const fs::path& out, const std::string& name, const TriMesh& m) {
  put(out / "obj", name + ".obj", io::encode_mesh(m, io::MeshFormat::obj));
  put(out / "draco", name + "_lossless.drc", io::encode_mesh(m, io::MeshFormat::draco));
  put(out / "draco", name + "_q11.drc",
      io::encode_mesh(m, io::MeshFormat::draco, {.draco_quantization_bits = 11}));
  put(out / "draco", name + "_seq.drc",
      io::encode_mesh(m, io::MeshFormat::draco, {.draco_compression_level = 10}));
  put(out / "draco", name + "_fast.drc",
      io::encode_mesh(m, io::MeshFormat::draco,
                      {.draco_quantization_bits = 14, .draco_compression_level = 0}));
  put(out / "glb", name + "_draco.glb", io::encode_mesh(m, io::MeshFormat::glb));
  put(out / "glb", name + "_q11.glb",
      io::encode_mesh(m, io::MeshFormat::glb, {.draco_quantization_bits = 11}));
  put(out / "glb", name + "_plain.glb",
      io::encode_mesh(m, io::MeshFormat::glb, {.glb_draco = false}));
  const auto om = [&](char sel, io::MeshFormat f, bool binary, const std::string& suffix) {
    put(out / "openmesh", name + suffix, std::string(1, sel) + io::encode_mesh(m, f, {.binary = binary}));
  };
  om('\0', io::MeshFormat::ply, true, "_bin.ply");
  om('\0', io::MeshFormat::ply, false, "_ascii.ply");
  om('\1', io::MeshFormat::off, false, ".off");
  om('\2', io::MeshFormat::stl, true, "_bin.stl");
  om('\2', io::MeshFormat::stl, false, "_ascii.stl");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_seed OUT_DIR [REAL_DIR]\n";
    return 2;
  }
  const fs::path out = argv[1];
  all_formats(out, "ico0", shapes::icosphere(0));
  all_formats(out, "ico1", shapes::icosphere(1, 3.0));
  all_formats(out, "ellipsoid", shapes::latlong_mesh(*shapes::parse_reference("ellipsoid:a=1,b=2,c=3"), 4, 6));
  {
    TriMesh open = trim(shapes::icosphere(1), 30);  // a mesh with a boundary
    all_formats(out, "open", open);
  }
  if (argc > 2 && fs::is_directory(argv[2])) {
    for (const auto& entry : fs::directory_iterator(argv[2])) {
      if (entry.path().extension() != ".obj") continue;
      try {
        const TriMesh m = io::read_mesh_file(entry.path().string());
        all_formats(out, entry.path().stem().string() + "_60", trim(m, 60));
      } catch (const std::exception& e) {
        std::cerr << entry.path() << ": " << e.what() << "\n";
      }
    }
  }
  // The glTF corpus (files other tools wrote), as they are.
  if (argc > 2 && fs::is_directory(fs::path(argv[2]) / "gltf")) {
    for (const auto& entry : fs::directory_iterator(fs::path(argv[2]) / "gltf")) {
      const auto ext = entry.path().extension();
      if ((ext != ".glb" && ext != ".gltf") || entry.file_size() > (size_t{1} << 20)) continue;
      std::ifstream in(entry.path(), std::ios::binary);
      put(out / "glb", entry.path().filename().string(),
          std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
    }
  }
  // Hand-written OBJ edge cases: polygons, v/vt/vn forms, relative indices, CRLF, comments.
  put(out / "obj", "forms.obj",
      "# comment\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0\r\nv 0 1 0\r\nvt 0 0\r\nvn 0 0 1\r\n"
      "f 1/1/1 2/1/1 3/1/1 4/1/1\r\nv 0 0 1\nf -1 -4 -3\ng x\ns 1\nusemtl m\nf 5//1 3//1 2//1");
  put(out / "obj", "big_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 2147483647\n");
  // Job options / pipeline: the providers read raw bytes; a few random seeds.
  std::mt19937 rng(12345);
  for (int i = 0; i < 8; ++i) {
    std::string s(64, '\0');
    for (char& c : s) c = static_cast<char>(rng());
    put(out / "job_options", "random" + std::to_string(i), s);
    put(out / "pipeline", "random" + std::to_string(i), s);
  }
  put(out / "job_options", "spec", std::string(40, '\0') + "walf\x04quadratic\x10torus:R=1,r=0.3");
#if REMESH_FUZZ_PROTO
  {
    // job_spec_fuzz: RemeshRequest{spec} with typical and edge-case options, and RemeshEvents.
    auto spec_seed = [&](const std::string& name, const auto& edit) {
      v1::RemeshRequest r;
      auto* s = r.mutable_spec();
      s->set_input_format(v1::MESH_FORMAT_OBJ);
      s->set_total_bytes(1234);
      edit(*s, *s->mutable_options());
      put(out / "job_spec", name, r.SerializeAsString());
    };
    spec_seed("default", [](auto&, auto&) {});
    spec_seed("optimize", [](auto&, auto& o) { o.set_optimize_iterations(10); o.set_degree(3); });
    spec_seed("adapt", [](auto&, auto& o) { o.set_adapt(true); o.set_target_edge_rel(0.5); });
    spec_seed("refine", [](auto& s, auto& o) {
      o.set_refine(v1::REFINE_ORDER_CUBIC);
      s.set_output_format(v1::MESH_FORMAT_VTU);
    });
    spec_seed("walton", [](auto& s, auto& o) {
      o.set_projection(v1::PROJECTION_WALTON);
      o.set_reference("torus:R=1,r=0.3");
      s.set_input_format(v1::MESH_FORMAT_DRACO);
      s.set_draco_quantization_bits(14);
    });
    spec_seed("evolve", [](auto& s, auto& o) {
      o.set_evolve_time(0.01);
      o.set_evolve_dt(0.001);
      o.set_adapt_every(3);
      s.set_time_limit_s(5);
    });
    spec_seed("bad_enum", [](auto& s, auto& o) {
      o.set_projection(static_cast<v1::Projection>(99));
      s.set_output_format(static_cast<v1::MeshFormat>(42));
    });
    v1::RemeshEvent ev;
    auto* m = ev.mutable_metrics();
    m->set_stage("optimize");
    m->set_iteration(3);
    m->mutable_ref()->set_ref_dist_max(1e-3);
    m->mutable_evolve()->set_radius_err(1e-4);
    put(out / "job_spec", "event_metrics", ev.SerializeAsString());
    ev.Clear();
    ev.mutable_summary()->add_timings()->set_stage("adapt");
    put(out / "job_spec", "event_summary", ev.SerializeAsString());
  }
#endif
  std::cout << "seed corpora written to " << out << "\n";
  return 0;
}

// Mesh I/O throughput: our OBJ reader vs OpenMesh's, OBJ writer, Draco encode/decode.
// A plain program that prints figures (run: build/bin/io_bench [grid_side], default 1001 ->
// 1,002,001 vertices, 2,000,000 triangles).
#include <OpenMesh/Core/IO/MeshIO.hh>  // before the mesh kernel (tri_mesh.h)

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <cstdlib>
#include <functional>
#include <random>
#include <sstream>
#include <string>

#include "core/io/mesh_io.h"
#include "core/mesh/tri_mesh.h"

namespace {

using remesh::TriMesh;
using remesh::Vec3;
using remesh::VertexHandle;
namespace io = remesh::io;

/// n x n grid on a wavy height field with random sub-ulp-ish jitter (full 17-digit output).
TriMesh make_grid(int n) {
  TriMesh m;
  m.reserve(static_cast<size_t>(n) * n, 3 * static_cast<size_t>(n) * n,
            2 * static_cast<size_t>(n) * n);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> jitter(-1e-4, 1e-4);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = double(i) / (n - 1), y = double(j) / (n - 1);
      m.add_vertex(Vec3(x + jitter(rng), y + jitter(rng), 0.1 * std::sin(6 * x) * std::cos(5 * y)));
    }
  auto id = [n](int i, int j) { return VertexHandle(i * n + j); };
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      m.add_face(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      m.add_face(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

/// Best of `reps` runs, in seconds of process CPU time (user + system), which is what the
/// comparison needs on a shared machine where wall time includes waiting for a core; the best
/// wall time is printed beside it.
double g_wall = 0;
double best_of(int reps, const std::function<void()>& f) {
  double best = 1e300;
  g_wall = 1e300;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    f();
    const double cpu = double(std::clock() - c0) / CLOCKS_PER_SEC;
    best = std::min(best, cpu);
    g_wall = std::min(g_wall,
                      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 1001;
  const TriMesh mesh = make_grid(n);
  std::printf("mesh: %zu vertices, %zu triangles\n", mesh.n_vertices(), mesh.n_faces());

  std::string obj;
  const double t_write = best_of(3, [&] { obj = io::encode_mesh(mesh, io::MeshFormat::obj); });
  const double mb = static_cast<double>(obj.size()) / 1e6;
  std::printf("OBJ size: %.1f MB\n", mb);
  std::printf("times: CPU seconds (best of runs), wall in brackets\n");
  std::printf("OBJ write (ours, to memory):        %7.3f s [%6.3f]  %7.1f MB/s\n", t_write, g_wall,
              mb / t_write);

  size_t faces = 0;
  const double t_ours = best_of(3, [&] {
    faces = io::decode_mesh(obj, io::MeshFormat::obj).n_faces();
  });
  std::printf("OBJ read (ours -> TriMesh):         %7.3f s [%6.3f]  %7.1f MB/s  (%zu faces)\n",
              t_ours, g_wall, mb / t_ours, faces);

  size_t om_faces = 0;
  const double t_om = best_of(2, [&] {
    TriMesh m;
    std::istringstream in(obj);
    OpenMesh::IO::Options opt;
    if (!OpenMesh::IO::read_mesh(m, in, ".obj", opt)) std::printf("OpenMesh read failed\n");
    om_faces = m.n_faces();
  });
  std::printf("OBJ read (OpenMesh, istringstream): %7.3f s [%6.3f]  %7.1f MB/s  (%zu faces)\n",
              t_om, g_wall, mb / t_om, om_faces);
  std::printf("speed-up ours / OpenMesh: %.1fx\n", t_om / t_ours);

  for (int bits : {0, 14}) {
    std::string drc;
    const double t_enc = best_of(2, [&] {
      drc = io::encode_mesh(mesh, io::MeshFormat::draco,
                            {.draco_quantization_bits = bits, .draco_compression_level = 7});
    });
    size_t df = 0;
    const double w_enc = g_wall;
    const double t_dec =
        best_of(2, [&] { df = io::decode_mesh(drc, io::MeshFormat::draco).n_faces(); });
    std::printf("Draco qp=%-2d cl=7: %8.1f KB  encode %6.3f s [%6.3f]  decode->TriMesh %6.3f s "
                "[%6.3f]  (%zu faces)\n",
                bits, static_cast<double>(drc.size()) / 1e3, t_enc, w_enc, t_dec, g_wall, df);
  }
  return 0;
}

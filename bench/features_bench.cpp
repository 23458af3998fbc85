// Features benchmark: fandisk and a ~100k-vertex flat-capped cylinder (two exact circular
// creases, irregular mesh) remeshed as `remesh-client run IN OUT --optimize 5 --adapt
// --target-edge-rel 1` does (feature detection at the default 60 deg). Prints the whole job's
// time and the time per adapt iteration, the vertex error (cylinder: to the exact surface;
// fandisk: to the faceted input), the crease error (cylinder: exact crease points to the mesh,
// and feature vertices to the exact creases; fandisk: points of the input's crease edges to
// the output) and the angles. The same measures of another program's output (the CGAL runner
// with --sharp-angle 40, say), and the inputs for it:
//   features_bench [--write-inputs DIR] [--measure cylinder|fandisk OUT.obj]
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>

#include "core/features/features.h"
#include "core/io/mesh_io.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/feature_shapes.h"
#include "tests/support/mesh_distance.h"

namespace {

using namespace remesh;

const shapes::CappedCylinder kCylinder(1.0, 1.0);
constexpr double kCylinderH = 0.0137;  // about 100k vertices

TriMesh read_obj(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return io::decode_mesh(ss.str(), io::MeshFormat::obj, {.repair = true});
}

TriMesh fandisk() { return read_obj(std::string(REMESH_REAL_DATA) + "/fandisk.obj"); }
TriMesh cylinder() { return shapes::capped_cylinder_mesh(kCylinder, kCylinderH, 0.5, 11); }

struct Errors {
  double vertex = 0, crease = 0, crease_vertex = -1;
};

Errors cylinder_errors(const TriMesh& out) {
  Errors e;
  for (VertexHandle v : out.vertices()) {
    const Vec3& x = out.point(v);
    e.vertex = std::max(e.vertex, (x - kCylinder.closest_point(x)).norm());
    if (features::on_feature(out, v)) e.crease_vertex = std::max(e.crease_vertex, *kCylinder.feature_distance(x));
  }
  const test_support::MeshDistance to_out(out, 4 * kCylinderH);
  for (double z : {-1.0, 1.0})
    for (int i = 0; i < 4000; ++i) {
      const double phi = 2 * M_PI * (i + 0.5) / 4000;
      e.crease = std::max(e.crease, to_out(Vec3(std::cos(phi), std::sin(phi), z)));
    }
  return e;
}

Errors fandisk_errors(const TriMesh& in, const TriMesh& out) {
  Errors e;
  const double h = quality::mean_edge_length(in);
  e.vertex = test_support::MeshDistance(in, 2 * h).max_from_vertices(out);
  TriMesh marked = in;
  features::mark_features(marked, {});
  const test_support::MeshDistance to_out(out, 2 * h);
  for (EdgeHandle ed : marked.edges()) {
    if (!marked.status(ed).feature()) continue;
    const HalfedgeHandle hh = marked.halfedge_handle(ed, 0);
    const Vec3 a = marked.point(marked.from_vertex_handle(hh)), b = marked.point(marked.to_vertex_handle(hh));
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) e.crease = std::max(e.crease, to_out((1 - t) * a + t * b));
  }
  return e;
}

void print(const char* who, const char* mesh, const TriMesh& out, const Errors& e, double total,
           double per_iteration) {
  const auto q = quality::quality_report(out);
  char cv[32] = "-";
  if (e.crease_vertex >= 0) std::snprintf(cv, sizeof cv, "%.3e", e.crease_vertex);
  std::printf("%-6s %-9s V %7zu  time %7.3f s  per iteration %7.4f s  vertex err %.3e  crease "
              "err %.3e  crease vertices %s  min %5.2f  max %6.2f  folded %lld\n",
              who, mesh, out.n_vertices(), total, per_iteration, e.vertex, e.crease, cv,
              q.min_angle_deg, q.max_angle_deg,
              static_cast<long long>(q.folded));
}

void run_ours(const char* name, const TriMesh& in) {
  pipeline::JobOptions o;
  o.optimize_iterations = 5;
  o.adapt = true;
  o.target_edge_rel = 1;
  const auto t0 = std::chrono::steady_clock::now();
  auto r = pipeline::run_pipeline(in, o);
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double adapt_s = 0;
  int its = 1;
  for (const auto& t : r.timings)
    if (t.stage == "adapt") adapt_s = t.seconds, its = std::max(t.iterations, 1);
  r.mesh.garbage_collection();
  const Errors e = std::strcmp(name, "cylinder") == 0 ? cylinder_errors(r.mesh) : fandisk_errors(in, r.mesh);
  print("ours", name, r.mesh, e, total, adapt_s / its);
}

}  // namespace

int main(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--write-inputs") && i + 1 < argc) {
      const std::string dir = argv[++i];
      std::ofstream(dir + "/cylinder.obj") << io::encode_mesh(cylinder(), io::MeshFormat::obj);
      std::printf("wrote %s/cylinder.obj (mean edge %.6g)\n", dir.c_str(),
                  quality::mean_edge_length(cylinder()));
      return 0;
    }
    if (!std::strcmp(argv[i], "--measure") && i + 2 < argc) {
      const std::string which = argv[i + 1];
      const TriMesh out = read_obj(argv[i + 2]);
      const Errors e = which == "cylinder" ? cylinder_errors(out) : fandisk_errors(fandisk(), out);
      print("given", which.c_str(), out, e, 0, 0);
      return 0;
    }
  }
  run_ours("fandisk", fandisk());
  run_ours("cylinder", cylinder());
  return 0;
}

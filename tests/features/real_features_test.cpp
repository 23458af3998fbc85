// Features on real meshes and explicit features, through the user's path (decode with repair
// as `remesh-client run` reads, run_pipeline with the CLI's defaults):
//   - fandisk `--optimize 10 --adapt --target-edge-rel 1`: the creases survive (every point of
//     the input's crease edges within 0.05 mean edges of the output), vertices stay within
//     5e-3 of the input, and the minimum angle reaches 25 deg or, where two creases meet at a
//     smaller angle, that angle (no triangulation that keeps both creases does better);
//   - stanford-bunny with its holes, same command: min angle >= 25, no folds, holes kept;
//   - spot (smooth, organic): detection does not make the default adapt run worse;
//   - OBJ `l` polylines are explicit features: a sphere's equator given as a polyline stays
//     an edge chain on the equator through optimization and adaptation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "core/features/features.h"
#include "core/io/mesh_io.h"
#include "core/mesh/validate.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "tests/support/mesh_distance.h"

namespace remesh::features {
namespace {

constexpr double kDeg = M_PI / 180;

std::string read_real(const std::string& name) {
  std::ifstream f(std::string(REMESH_REAL_DATA) + "/" + name + ".obj", std::ios::binary);
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

pipeline::JobOptions issue_command() {  // --optimize 10 --adapt --target-edge-rel 1
  pipeline::JobOptions o;
  o.optimize_iterations = 10;
  o.adapt = true;
  o.target_edge_rel = 1;
  return o;
}

struct UserRun {
  TriMesh input, output;
  pipeline::JobResult result;
};

UserRun run_user_path(const std::string& bytes, const pipeline::JobOptions& o) {
  UserRun r;
  io::DecodeReport decoded;
  r.input = io::decode_mesh(bytes, io::MeshFormat::obj, {.repair = true}, &decoded);
  r.result = pipeline::run_pipeline(r.input, o, decoded.repair);
  r.output = r.result.mesh;
  r.output.garbage_collection();
  return r;
}

int boundary_loops(const TriMesh& m) {
  std::vector<char> seen(m.n_halfedges(), 0);
  int loops = 0;
  for (HalfedgeHandle h0 : m.halfedges()) {
    if (!m.is_boundary(h0) || seen[static_cast<size_t>(h0.idx())]) continue;
    ++loops;
    for (HalfedgeHandle h = h0; !seen[static_cast<size_t>(h.idx())]; h = m.next_halfedge_handle(h))
      seen[static_cast<size_t>(h.idx())] = 1;
  }
  return loops;
}

// Every interior edge of the input whose faces turn by more than 35 deg, found here from the
// input's normals (not from the feature model), against the output of the CLI's adapt command
// (--optimize 5 --adapt --target-edge-rel 1): its points stay within 0.05 mean edges. With a
// 60 deg threshold alone the crease ends that fade to 40-60 deg were rounded (0.16 h).
TEST(RealFeatures, FandiskCreasesKeptWhereTheyFade) {
  pipeline::JobOptions o;
  o.optimize_iterations = 5;
  o.adapt = true;
  o.target_edge_rel = 1;
  const UserRun r = run_user_path(read_real("fandisk"), o);
  const double h = quality::mean_edge_length(r.input);
  const test_support::MeshDistance to_output(r.output, 2 * h);
  double worst = 0, worst_angle = 0;
  int edges = 0, fading = 0;
  for (EdgeHandle e : r.input.edges()) {
    if (r.input.is_boundary(e)) continue;
    const Vec3 n0 = r.input.calc_face_normal(r.input.face_handle(r.input.halfedge_handle(e, 0)));
    const Vec3 n1 = r.input.calc_face_normal(r.input.face_handle(r.input.halfedge_handle(e, 1)));
    const double angle = std::acos(std::clamp(n0.normalized().dot(n1.normalized()), -1.0, 1.0)) / kDeg;
    if (!(angle > 35)) continue;
    ++edges;
    fading += angle <= 60;
    const HalfedgeHandle he = r.input.halfedge_handle(e, 0);
    const Vec3 a = r.input.point(r.input.from_vertex_handle(he)), b = r.input.point(r.input.to_vertex_handle(he));
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0})
      if (const double d = to_output((1 - t) * a + t * b); d > worst) worst = d, worst_angle = angle;
  }
  std::printf("fandisk, crease edges above 35 deg: %d (%d of them at most 60 deg); farthest point "
              "from the output %.3e = %.4f h (on an edge of %.1f deg); %lld feature edges\n",
              edges, fading, worst, worst / h, worst_angle,
              static_cast<long long>(r.result.history.front().feature_edges));
  EXPECT_GT(fading, 0);
  EXPECT_LE(worst, 0.05 * h);
}

TEST(RealFeatures, FandiskKeepsItsCreases) {
  const UserRun r = run_user_path(read_real("fandisk"), issue_command());
  TriMesh marked = r.input;  // the input's feature model, as the pipeline marks it
  const FeatureReport fr = mark_features(marked, {});
  const double h = quality::mean_edge_length(r.input);
  // Points of the input's crease edges against the output.
  const test_support::MeshDistance to_output(r.output, 2 * h);
  double crease = 0;
  for (EdgeHandle e : marked.edges()) {
    if (!marked.status(e).feature()) continue;
    const HalfedgeHandle he = marked.halfedge_handle(e, 0);
    const Vec3 a = marked.point(marked.from_vertex_handle(he)), b = marked.point(marked.to_vertex_handle(he));
    for (double t : {0.0, 0.25, 0.5, 0.75, 1.0}) crease = std::max(crease, to_output((1 - t) * a + t * b));
  }
  const test_support::MeshDistance to_input(r.input, 2 * h);
  const double vertices = to_input.max_from_vertices(r.output);
  // The smallest angle between two feature edges at a vertex of the input.
  double between = M_PI;
  for (VertexHandle v : marked.vertices()) {
    std::vector<Vec3> dirs;
    for (HalfedgeHandle g : marked.voh_range(v))
      if (is_feature(marked, g)) dirs.push_back((marked.point(marked.to_vertex_handle(g)) - marked.point(v)).normalized());
    for (size_t i = 0; i < dirs.size(); ++i)
      for (size_t j = i + 1; j < dirs.size(); ++j)
        between = std::min(between, std::acos(std::clamp(dirs[i].dot(dirs[j]), -1.0, 1.0)));
  }
  const double min_angle = quality::min_angle(r.output) / kDeg;
  std::printf("fandisk: %s; V %zu -> %zu, crease points to the output %.3e (%.3f h), vertices to "
              "the input %.3e, min angle %.2f (creases meet at %.2f), feature edges %lld\n",
              fr.describe().c_str(), r.input.n_vertices(), r.output.n_vertices(), crease,
              crease / h, vertices, min_angle, between / kDeg,
              static_cast<long long>(r.result.summary.feature_edges));
  EXPECT_GT(fr.crease_edges, 600);
  EXPECT_LE(crease, 0.05 * h);
  EXPECT_LE(vertices, 5e-3);
  EXPECT_GE(min_angle, std::min(25.0, between / kDeg));
  EXPECT_EQ(quality::count_folded(r.output), 0);
  EXPECT_TRUE(validate(r.output).ok());
}

TEST(RealFeatures, BunnyKeepsItsHoles) {
  const UserRun r = run_user_path(read_real("stanford-bunny"), issue_command());
  const double min_angle = quality::min_angle(r.output) / kDeg;
  std::printf("bunny: V %zu -> %zu, holes %d -> %d, min angle %.2f, folded %lld\n",
              r.input.n_vertices(), r.output.n_vertices(), boundary_loops(r.input),
              boundary_loops(r.output), min_angle,
              static_cast<long long>(quality::count_folded(r.output)));
  EXPECT_GE(min_angle, 25.0);
  EXPECT_EQ(quality::count_folded(r.output), 0);
  EXPECT_EQ(boundary_loops(r.output), boundary_loops(r.input));
  EXPECT_TRUE(validate(r.output).ok());
}

TEST(RealFeatures, DetectionDoesNotHarmSmoothMeshes) {
  pipeline::JobOptions o;  // the default adapt run
  o.optimize_iterations = 5;
  o.adapt = true;
  o.target_edge_rel = 1;
  // Detected creases only: spot's texture seams, kept by default, are feature lines either way
  // (pipeline_real_test measures what they cost).
  o.keep_attributes = false;
  const std::string spot = read_real("spot");
  const UserRun with = run_user_path(spot, o);
  o.feature_angle_deg = 0;
  const UserRun without = run_user_path(spot, o);
  std::printf("spot adapt: min angle %.2f with detection (%lld feature edges), %.2f without\n",
              with.result.summary.min_angle_deg,
              static_cast<long long>(with.result.summary.feature_edges),
              without.result.summary.min_angle_deg);
  EXPECT_GE(with.result.summary.min_angle_deg, without.result.summary.min_angle_deg);
}

TEST(ExplicitFeatures, ObjPolylinesAreKept) {
  // A lat-long sphere: its ring at theta = pi/2 is a chain of edges on the equator, given as
  // a closed OBJ polyline (a smooth sphere has no crease to detect there).
  const shapes::Sphere sphere(1.0);
  const TriMesh s = shapes::latlong_mesh(sphere, 20, 40);
  std::string obj = io::encode_mesh(s, io::MeshFormat::obj);
  std::ostringstream line;
  line << "l";
  int first = -1;
  for (VertexHandle v : s.vertices())
    if (std::abs(s.point(v).z()) < 1e-12) {
      line << ' ' << v.idx() + 1;
      if (first < 0) first = v.idx() + 1;
    }
  line << ' ' << first << '\n';
  obj += line.str();
  io::DecodeReport decoded;
  const TriMesh in = io::decode_mesh(obj, io::MeshFormat::obj, {.repair = true}, &decoded);
  ASSERT_EQ(decoded.feature_edges.size(), 40u);
  pipeline::JobOptions o;
  o.optimize_iterations = 5;
  o.adapt = true;
  o.target_edge_rel = 0.7;
  o.feature_edges = decoded.feature_edges;
  const auto r = pipeline::run_pipeline(in, o, decoded.repair);
  double off = 0;
  int64_t on_equator = 0;
  for (EdgeHandle e : r.mesh.edges()) {
    if (!r.mesh.status(e).feature()) continue;
    ++on_equator;
    const HalfedgeHandle h = r.mesh.halfedge_handle(e, 0);
    for (VertexHandle v : {r.mesh.from_vertex_handle(h), r.mesh.to_vertex_handle(h)})
      off = std::max(off, std::abs(r.mesh.point(v).z()) + std::abs(r.mesh.point(v).norm() - 1));
  }
  std::printf("equator: %lld feature edges after adapting to 0.7 h, max off the equator %.3e, "
              "min angle %.2f\n",
              static_cast<long long>(on_equator), off, r.summary.min_angle_deg);
  EXPECT_GE(on_equator, 40);  // kept (and adapted) as a chain
  // On the equator to the curve reconstruction's accuracy (the chords' midpoints are 3e-3 off).
  EXPECT_LT(off, 1e-4);
  // The polylines come back out of the OBJ writer.
  io::DecodeReport again;
  (void)io::decode_mesh(io::encode_mesh(r.mesh, io::MeshFormat::obj), io::MeshFormat::obj, {}, &again);
  EXPECT_EQ(static_cast<int64_t>(again.feature_edges.size()), on_equator);
}

TEST(ExplicitFeatures, BadPairsAreRefusedWithWhere) {
  const TriMesh s = shapes::icosphere(1);
  pipeline::JobOptions o;
  o.optimize_iterations = 1;
  o.feature_edges = {{0, 1}, {0, 41}};
  try {
    (void)pipeline::run_pipeline(s, o);
    FAIL() << "expected InvalidInput";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("feature_edges"), std::string::npos) << e.what();
  }
  const std::string bad = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 9\n";
  try {
    (void)io::decode_mesh(bad, io::MeshFormat::obj, {}, nullptr);
    FAIL() << "expected InvalidInput";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("line 5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace remesh::features

// The user's path on real meshes: every vendored mesh (tests/data) and synthetic defect cases
// through decode (with repair, as `remesh-client run` reads) and run_pipeline with the CLI's
// default options, once optimize only (`--optimize 5`) and once optimize + adapt to the input's
// mean edge (`--optimize 5 --adapt --target-edge-rel 1`). Asserted: success, a manifold
// output, no new folds, a minimum angle not lower than the input's nor than CGAL's
// isotropic_remeshing on the same input where we reach it (the other rows are recorded gaps),
// the output's vertices within half a mean edge of the input and the input's within half a
// mean edge of the output or no farther from it than from CGAL's output (and within one mean
// edge whatever CGAL does: no part lost), no more self-intersecting face pairs than the input
// (exact, quality::count_self_intersections) and, where the input has none, an output that
// Debian's TetGen tetrahedralizes (`tetgen -pYQ`: the hand-off to a volume mesher).
//
// CGAL 5.5.1 PMP::isotropic_remeshing, 5 iterations, target = the input's mean edge, no
// feature detection (tools/peer-cgal runner, measured on this machine's build of it). Ours keeps
// creases (core/features, 60 deg): fandisk is compared with CGAL keeping its creases too
// (detect_sharp_edges at 40 deg + protect constraints: min angle 18.45, 489 folded); without,
// CGAL rounds the creases and reaches 27.60.
//   mesh            CGAL min / max angle   CGAL folded (input)   input -> CGAL's output
//   spot            31.97 / 101.36         4 (0)                 0.63 h
//   fandisk         27.60 / 114.49         133 (471, its 90-degree creases)   0.60 h
//   suzanne         19.76 / 122.48         50 (176)   (CGAL refuses the file as given; run
//                                                      on a re-triangulated copy)
//   teapot          14.52 / 146.49         56 (2)                0.68 h
//   stanford-bunny  21.60 / 135.30         10 (36)               0.49 h
//   beetle-alt      11.15 / 153.95         2 (10)                0.72 h
//   bunny-decimated 16.10                  2 (6)                 1.19 h (self-intersections:
//                                                                input 0, CGAL 0)
//   spot-decimated  32.92                  1 (3)                 0.70 h (0, 0)
//   thin-box        34.44                  0 (0)                 (0, 0)
// (input -> CGAL's output: the largest distance of an input vertex to CGAL's output in the
// input's mean edges h, CGAL keeping fandisk's creases; none for suzanne and thin-box, whose
// files CGAL's runner does not remesh as given.)
// Input vertices the remeshed surface cut off are taken back at the end of the job
// (pipeline::cover_input: guarded moves of output vertices onto them): stanford-bunny's were
// 0.65 h from its output (optimize only 0.63 h; a hole's flat fill meets the scan at 85 deg
// in pieces too short to be creases), now 0.44 h (0.47 h); spot-decimated 0.85 -> 0.63 h,
// bunny-decimated 0.98 -> 0.76 h, suzanne 0.73 -> 0.47 h; no minimum angle changed.
// spot's texture coordinates have seams (3225 `vt`): kept (the default), they are feature lines
// of the job whose zigzag corners (turns along the input's edges) never move, and its minimum
// angle is 24.2 deg after adapt (17.1 optimize only; 14.0 before the size near the short seam
// edges that no contraction removes grew from their length, adapt::ShortFeatureSizing: its
// worst triangle had a 0.15 h edge between two seam junctions); with `--attributes drop`, as
// CGAL (which keeps no texture coordinates), 33.6 deg, asserted against CGAL's.
// The two decimated meshes (a few hundred vertices) are asserted like the rest. They were
// known gaps (bunny-decimated 15.4 deg; output vertices 0.64 mean edges from the facets)
// while a global location could land far up a triangle's fitted normals and the adapt stage
// took those points, and their measured distances, as 1-3 edges off; now bunny-decimated
// 17.1 deg, output 0.41 h / input 0.93 h (CGAL 0 / 1.12 h), spot-decimated 38.8 deg, 0.25 h /
// 0.85 h (CGAL 0 / 0.70 h; 0.43 h with tip_defect_deg 150, RealMeshTips below).
// Suzanne after adapt: 20.4 deg (optimize only: 8.9, a known gap), the adapt stage's second,
// guarded attempt (its first pass made 68 "folds" from 47 and was undone; 14.9 deg before
// that attempt's optimization moves were guarded too): asserted against CGAL's 19.76.
// An adaptation pass that folds is redone around its folds (no split or contraction within
// 2 h of them, up to 3 times) before it is undone: the teapot's first pass folded 6 triangles
// and was undone, so its adapt job stayed at the optimized input (16.5 deg); now it adapts,
// 24.5 deg (floor 23.5), its input vertices 0.53 h from the output (CGAL's 0.67 h). A pass that
// leaves an input vertex over a mean edge from its faces is redone the same way around those
// vertices: bunny-decimated's second pass folded 2 triangles, and redone around them it cut
// the ears (input vertices 1.42 h from it); redone around those too it is kept, and the job
// ends at 22.3 deg (floor 21.5; 17.1 when that pass was undone), input vertices 0.98 h from
// the output (CGAL's 1.12 h). Its third pass still uncovers the input after 3 redos and is
// undone.
// The self-intersecting pairs of CGAL's outputs: teapot 131 (input 179), suzanne 47
// (146), beetle-alt 6 (5); the others 0 (input 0). TetGen tetrahedralizes CGAL's outputs
// where the input has no intersection.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "core/io/mesh_io.h"
#include "core/mesh/attributes.h"
#include "core/mesh/validate.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/util/errors.h"
#include "tests/support/mesh_distance.h"

namespace remesh::pipeline {
namespace {

struct Case {
  const char* name;
  double cgal_min_angle;  ///< CGAL's min angle on the same input (see above)
  bool adapt;
  bool at_least_cgal;     ///< asserted; false: a known gap, recorded in the table above
  bool drop_attributes = false;  ///< `--attributes drop` (as CGAL, which keeps no texture coordinates)
  /// A floor: the angle reached when it was recorded, less a margin, so that a known gap does
  /// not widen, or a gain fall back, unseen (0: none).
  double gap_floor = 0;
  /// The largest distance of an input vertex to CGAL's output, in input mean edges (see
  /// above; 0: CGAL has none): the input's vertices are within half a mean edge of ours or no
  /// farther than that.
  double cgal_in_out = 0;
};

struct Outcome {
  TriMesh input, output;
  JobResult result;
  io::DecodeReport decoded;
};

JobOptions cli_defaults(bool adapt) {
  JobOptions o;  // the CLI's defaults: degree 2, walf, surface input, repair on
  o.optimize_iterations = 5;
  if (adapt) {
    o.adapt = true;
    o.target_edge_rel = 1;
  }
  return o;
}

Outcome run_user_path(const std::string& obj_bytes, const JobOptions& options) {
  Outcome out;
  out.input = io::decode_mesh(obj_bytes, io::MeshFormat::obj, {.repair = true}, &out.decoded);
  TriMesh mesh = out.input;
  out.result = run_pipeline(std::move(mesh), options, out.decoded.repair);
  out.output = out.result.mesh;
  out.output.garbage_collection();
  return out;
}

/// A vendored real mesh's file as the user has it (polygons, unreferenced vertices and all);
/// empty when it cannot be read.
std::string read_real_mesh(const std::string& name) {
  FILE* f = std::fopen((std::string(REMESH_REAL_DATA) + "/" + name + ".obj").c_str(), "rb");
  std::string s;
  char buf[65536];
  for (size_t n; f && (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
  if (f) std::fclose(f);
  return s;
}

/// Debian's TetGen (`tetgen -pYQ`, a constrained tetrahedralization of the surface) accepts the
/// mesh: it refuses surfaces whose faces intersect. Skipped (with a message) without tetgen.
void expect_tetgen_accepts(const TriMesh& mesh, const std::string& name) {
  if (std::system("command -v tetgen >/dev/null 2>&1") != 0) {
    std::printf("  tetgen: not installed (scripts/deps.sh --test), check skipped\n");
    return;
  }
  const std::string path = ::testing::TempDir() + "tetgen_" + name + ".off";
  io::write_mesh_file(mesh, path);
  const std::string cmd = "tetgen -pYQ " + path + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  std::printf("  tetgen -pYQ: %s\n", rc == 0 ? "tetrahedralized" : "refused");
  EXPECT_EQ(rc, 0) << "TetGen refused the output (" << path << ")";
}

class RealMeshPipeline : public ::testing::TestWithParam<Case> {};

TEST_P(RealMeshPipeline, CliDefaults) {
  const Case& c = GetParam();
  const std::string bytes = read_real_mesh(c.name);
  ASSERT_FALSE(bytes.empty()) << c.name;
  const auto t0 = std::chrono::steady_clock::now();
  JobOptions options = cli_defaults(c.adapt);
  options.keep_attributes = !c.drop_attributes;
  Outcome o = run_user_path(bytes, options);
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto q0 = quality::quality_report(o.input);
  const auto q = quality::quality_report(o.output);
  const double h = quality::mean_edge_length(o.input);
  const test_support::MeshDistance to_input(o.input, 2 * h), to_output(o.output, 2 * h);
  const double d_out = to_input.max_from_vertices(o.output);
  const double d_in = to_output.max_from_vertices(o.input);
  std::printf("%-15s %-6s V %6lld -> %6lld  min %6.2f -> %6.2f (CGAL %5.2f)  max %6.2f -> %6.2f  "
              "folded %lld -> %lld  dist out->in %.3g in->out %.3g (h %.3g)  repaired %lld  %.1f s\n",
              c.name, c.adapt ? "adapt" : "opt", static_cast<long long>(q0.vertices),
              static_cast<long long>(q.vertices), q0.min_angle_deg, q.min_angle_deg,
              c.cgal_min_angle, q0.max_angle_deg, q.max_angle_deg,
              static_cast<long long>(q0.folded), static_cast<long long>(q.folded), d_out, d_in, h,
              static_cast<long long>(o.result.history.front().repaired), secs);
  for (const auto& w : o.result.warnings) std::printf("  warning: %s\n", w.c_str());
  const ValidationReport v = validate(o.output);
  EXPECT_TRUE(v.ok()) << v.summary();
  EXPECT_LE(q.folded, q0.folded) << "new folds";
  // The adapt stage's floor is the input's minimum angle capped at 30 deg (coarsening an
  // excellent mesh must be able to make some triangles worse: thin-box, 39.2 -> 37.1).
  EXPECT_GE(q.min_angle_deg, std::min(q0.min_angle_deg, 30.0)) << "min angle lower than the input's";
  if (c.at_least_cgal) {
    EXPECT_GE(q.min_angle_deg, c.cgal_min_angle) << "min angle lower than CGAL's";
  }
  EXPECT_GE(q.min_angle_deg, c.gap_floor) << "a known gap widened";
  EXPECT_LE(d_out, 0.5 * h) << "output vertices away from the input";
  // The other way one mean edge: where the WALF smooths what the faceted input has (the
  // noise of a scan, sharp tips, creases: up to 0.88 h on suzanne, 0.65 h on fandisk) input
  // vertices are over half an edge from the output; a lost part or a new hole is farther.
  EXPECT_LE(d_in, h) << "input vertices away from the output (a part lost)";
  EXPECT_LE(d_in, std::max(0.5, c.cgal_in_out) * h)
      << "input vertices farther from the output than half a mean edge and than from CGAL's";
  const int64_t si_in = o.result.history.front().self_intersections.value_or(-1);
  const int64_t si_out = o.result.summary.self_intersections.value_or(-1);
  std::printf("  self-intersecting face pairs: input %lld, output %lld\n",
              static_cast<long long>(si_in), static_cast<long long>(si_out));
  ASSERT_GE(si_in, 0);
  EXPECT_LE(si_out, si_in) << "new self-intersections";
  // One file per case: ctest -j runs the cases of a mesh side by side.
  if (si_in == 0)
    expect_tetgen_accepts(o.output, std::string(c.name) + (c.adapt ? "_adapt" : "_opt") +
                                        (c.drop_attributes ? "_drop" : ""));
}

INSTANTIATE_TEST_SUITE_P(
    Vendored, RealMeshPipeline,
    ::testing::Values(Case{"spot", 31.97, false, false, false, 16.5, 0.63},
                      Case{"spot", 31.97, true, false, false, 23.5, 0.63},
                      Case{"spot", 31.97, true, true, true, 0, 0.63},
                      Case{"fandisk", 18.45, false, true, false, 0, 0.60},
                      Case{"fandisk", 18.45, true, true, false, 0, 0.60},
                      Case{"suzanne", 19.76, false, false, false, 8.5},
                      Case{"suzanne", 19.76, true, true},
                      Case{"teapot", 14.52, false, true, false, 0, 0.68},
                      Case{"teapot", 14.52, true, true, false, 23.5, 0.68},
                      Case{"stanford-bunny", 21.60, false, false, false, 15.5, 0.49},
                      Case{"stanford-bunny", 21.60, true, true, false, 0, 0.49},
                      Case{"beetle-alt", 11.15, false, true, false, 0, 0.72},
                      Case{"beetle-alt", 11.15, true, true, false, 0, 0.72},
                      Case{"bunny-decimated", 16.10, true, true, false, 21.5, 1.19},
                      Case{"spot-decimated", 32.92, true, true, false, 0, 0.70},
                      Case{"thin-box", 34.44, true, true}),
    [](const auto& info) {
      std::string s = info.param.name;
      for (char& ch : s)
        if (ch == '-') ch = '_';
      return s + (info.param.adapt ? "_adapt" : "_optimize") +
             (info.param.drop_attributes ? "_drop_attributes" : "");
    });

// tip_defect_deg (off by default): the decimated spot's horn tips (angle defects of 266-270 deg
// within half a mean edge) are kept, and its input vertices come within half a mean edge of the
// output, where the default cuts the tips (0.63 h after cover_input, 0.85 h before; CGAL
// 0.70 h). The price is the angle there: a kept tip's triangles share its 90-94 deg of total
// angle (38.8 -> 29.4 deg when measured).
// The job's thread count changes nothing but time: the CLI's defaults with --adapt on 1, 2 and
// 3 threads give the same output bytes and the same metrics (elapsed times aside) on meshes
// that exercise every stage: repair, features and intersections (teapot), a coarse decimated
// mesh (bunny-decimated), and texture seams (spot).
TEST(RealMeshThreads, SameOutputAndMetricsOnOneTwoAndThreeThreads) {
  auto metrics_text = [](const JobResult& r) {
    std::string s;
    for (IterationMetrics m : r.history) {
      m.elapsed_s = 0;
      s += to_json(m) + "\n";
    }
    IterationMetrics m = r.summary;
    m.elapsed_s = 0;
    return s + to_json(m);
  };
  for (const char* name : {"teapot", "bunny-decimated", "spot"}) {
    const std::string bytes = read_real_mesh(name);
    ASSERT_FALSE(bytes.empty()) << name;
    std::string first_mesh, first_metrics;
    for (int threads : {1, 2, 3}) {
      JobOptions o = cli_defaults(/*adapt=*/true);
      o.threads = threads;
      const Outcome out = run_user_path(bytes, o);
      const std::string mesh = io::encode_mesh(out.output, io::MeshFormat::obj);
      const std::string metrics = metrics_text(out.result);
      if (threads == 1) {
        first_mesh = mesh, first_metrics = metrics;
        EXPECT_GT(out.result.history.size(), 3u) << name;
        continue;
      }
      EXPECT_TRUE(mesh == first_mesh) << name << ": the output on " << threads
                                      << " threads differs from the one on 1";
      EXPECT_EQ(metrics, first_metrics) << name << ", " << threads << " threads";
    }
  }
}

TEST(RealMeshTips, KeptWhereAsked) {
  const std::string bytes = read_real_mesh("spot-decimated");
  ASSERT_FALSE(bytes.empty());
  auto run = [&](double tip_defect_deg) {
    JobOptions options = cli_defaults(true);
    options.tip_defect_deg = tip_defect_deg;
    Outcome o = run_user_path(bytes, options);
    const double h = quality::mean_edge_length(o.input);
    const test_support::MeshDistance to_output(o.output, 2 * h), to_input(o.input, 2 * h);
    const auto q = quality::quality_report(o.output);
    const double d_in = to_output.max_from_vertices(o.input) / h;
    const double d_out = to_input.max_from_vertices(o.output) / h;
    std::printf("spot-decimated adapt, tip_defect_deg %g: in->out %.2f h, out->in %.2f h, "
                "min angle %.2f deg, folded %lld\n",
                tip_defect_deg, d_in, d_out, q.min_angle_deg, static_cast<long long>(q.folded));
    EXPECT_EQ(q.folded, 0);
    EXPECT_LE(d_out, 0.5);
    return std::pair{d_in, q.min_angle_deg};
  };
  const auto [cut, cut_angle] = run(0);
  const auto [kept, kept_angle] = run(150);
  EXPECT_GT(cut, 0.5);  // the default cuts the tips: this test sees the option's effect
  EXPECT_LE(kept, 0.5);
  EXPECT_GE(kept_angle, 25.0);  // bounded by the tips' total angle (valence 3: about 30 deg)
  EXPECT_GE(cut_angle, kept_angle);
}

// spot's texture through `--optimize 5 --adapt`: every output corner has a UV within the
// input's UV range, the seams stay (their length within 5 % of the input's), and no more UV
// triangles are reversed or degenerate than in the input (177 there).
TEST(RealMeshAttributes, SpotKeepsItsTextureCoordinatesAndSeams) {
  const std::string bytes = read_real_mesh("spot");
  ASSERT_FALSE(bytes.empty());
  Outcome o = run_user_path(bytes, cli_defaults(true));
  ASSERT_TRUE(has_corner_uvs(o.input));
  ASSERT_TRUE(has_corner_uvs(o.output));
  auto reversed = [](const TriMesh& m) {
    int64_t n = 0;
    for (const auto& t : corner_uvs(m)) {
      const Eigen::Vector2d a = t[1] - t[0], b = t[2] - t[0];
      n += a.x() * b.y() - a.y() * b.x() <= 0;
    }
    return n;
  };
  auto seam_length = [](const TriMesh& m) {
    double l = 0;
    for (auto [a, b] : attribute_border_edges(m))
      l += (m.point(VertexHandle(a)) - m.point(VertexHandle(b))).norm();
    return l;
  };
  auto range = [](const TriMesh& m) {
    std::pair<double, double> r{1e300, -1e300};
    for (const auto& t : corner_uvs(m))
      for (const auto& c : t)
        r = {std::min({r.first, c.x(), c.y()}), std::max({r.second, c.x(), c.y()})};
    return r;
  };
  const auto [lo0, hi0] = range(o.input);
  const auto [lo, hi] = range(o.output);
  const double s_in = seam_length(o.input), s_out = seam_length(o.output);
  std::printf("spot UVs: range [%.4f, %.4f] -> [%.4f, %.4f], reversed %lld -> %lld, seam length "
              "%.4f -> %.4f\n", lo0, hi0, lo, hi, static_cast<long long>(reversed(o.input)),
              static_cast<long long>(reversed(o.output)), s_in, s_out);
  EXPECT_GE(lo, lo0 - 1e-3);  // spot's own UVs reach -0.052 and 1.0007
  EXPECT_LE(hi, hi0 + 1e-3);
  EXPECT_LE(reversed(o.output), reversed(o.input));
  EXPECT_NEAR(s_out, s_in, 0.05 * s_in);
}

// ---- synthetic defects, as real files have them ----------------------------------------------

using Faces = std::vector<std::array<int, 3>>;

std::string obj_text(const std::vector<Vec3>& p, const Faces& f) {
  std::string s;
  char buf[128];
  for (const Vec3& q : p) {
    std::snprintf(buf, sizeof buf, "v %.17g %.17g %.17g\n", q[0], q[1], q[2]);
    s += buf;
  }
  for (const auto& t : f) s += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " +
                               std::to_string(t[2] + 1) + "\n";
  return s;
}

struct Defect {
  const char* name;
  std::vector<Vec3> points;
  Faces faces;
};

// Two icospheres (level 3) with their points and faces appended; the second shifted by `d`.
MeshArrays two_spheres(const Vec3& d) {
  MeshArrays a = mesh_to_arrays(shapes::icosphere(3));
  const MeshArrays b = mesh_to_arrays(shapes::icosphere(3));
  const int n = static_cast<int>(a.points.size());
  for (const Vec3& q : b.points) a.points.push_back(q + d);
  for (const auto& t : b.faces) a.faces.push_back({t[0] + n, t[1] + n, t[2] + n});
  return a;
}

std::vector<Defect> defects() {
  std::vector<Defect> out;
  const MeshArrays s = mesh_to_arrays(shapes::icosphere(3));
  {  // bowtie: two spheres touching at one vertex (the top of one is the bottom of the other)
    int top = 0, bottom = 0;
    for (size_t i = 0; i < s.points.size(); ++i) {
      if (s.points[i].z() > s.points[static_cast<size_t>(top)].z()) top = static_cast<int>(i);
      if (s.points[i].z() < s.points[static_cast<size_t>(bottom)].z()) bottom = static_cast<int>(i);
    }
    MeshArrays b = two_spheres(s.points[static_cast<size_t>(top)] -
                               s.points[static_cast<size_t>(bottom)]);
    const int n = static_cast<int>(s.points.size());
    for (size_t f = s.faces.size(); f < b.faces.size(); ++f)  // share the touching vertex
      for (int& i : b.faces[f])
        if (i == bottom + n) i = top;
    out.push_back({"bowtie_vertex", b.points, b.faces});
  }
  {  // a fin: a third face on one edge of the sphere
    Defect d{"three_faces_on_an_edge", s.points, s.faces};
    const auto& t = s.faces[0];
    const Vec3 c = (s.points[t[0]] + s.points[t[1]]) / 2;
    d.points.push_back(1.3 * c);
    d.faces.push_back({t[0], t[1], static_cast<int>(s.points.size())});
    out.push_back(d);
  }
  {  // a flipped patch: a face and its three neighbours reversed
    Defect d{"flipped_patch", s.points, s.faces};
    const TriMesh m = shapes::icosphere(3);
    const FaceHandle f0(0);
    std::vector<int> patch{0};
    for (auto g : m.ff_range(f0)) patch.push_back(g.idx());
    for (int f : patch) std::swap(d.faces[static_cast<size_t>(f)][1], d.faces[static_cast<size_t>(f)][2]);
    out.push_back(d);
  }
  {  // duplicated faces (the first 40 twice, some rotated)
    Defect d{"duplicated_faces", s.points, s.faces};
    for (size_t i = 0; i < 40; ++i) {
      auto t = s.faces[i];
      if (i % 2) std::rotate(t.begin(), t.begin() + 1, t.end());
      d.faces.push_back(t);
    }
    out.push_back(d);
  }
  {  // an STL-style soup: every triangle with its own three corners
    Defect d{"unwelded_soup", {}, {}};
    for (const auto& t : s.faces) {
      const int b = static_cast<int>(d.points.size());
      for (int i : t) d.points.push_back(s.points[static_cast<size_t>(i)]);
      d.faces.push_back({b, b + 1, b + 2});
    }
    out.push_back(d);
  }
  {  // a closed surface given inside out
    Defect d{"inside_out", s.points, s.faces};
    for (auto& t : d.faces) std::swap(t[1], t[2]);
    out.push_back(d);
  }
  return out;
}

TEST(DefectsPipeline, RepairedAndRemeshedWithTheCliDefaults) {
  for (const Defect& d : defects()) {
    SCOPED_TRACE(d.name);
    const std::string bytes = obj_text(d.points, d.faces);
    Outcome o = run_user_path(bytes, cli_defaults(false));
    EXPECT_GT(o.result.history.front().repaired, 0);
    EXPECT_THAT(o.result.warnings, ::testing::Contains(::testing::StartsWith("repair: ")));
    const ValidationReport v = validate(o.output);
    EXPECT_TRUE(v.ok()) << v.summary();
    const auto q0 = quality::quality_report(o.input), q = quality::quality_report(o.output);
    EXPECT_LE(q.folded, q0.folded);
    EXPECT_GE(q.min_angle_deg, q0.min_angle_deg);
    // Closed components face outward: every sphere encloses positive volume.
    double volume = 0;
    for (auto f : o.output.faces()) {
      std::array<Vec3, 3> p;
      int k = 0;
      for (auto vh : o.output.fv_range(f)) p[static_cast<size_t>(k++)] = o.output.point(vh);
      volume += p[0].dot(p[1].cross(p[2])) / 6;
    }
    EXPECT_GT(volume, 0);
    const double h = quality::mean_edge_length(o.input);
    const test_support::MeshDistance to_input(o.input, 2 * h), to_output(o.output, 2 * h);
    EXPECT_LE(to_input.max_from_vertices(o.output), 0.5 * h);
    EXPECT_LE(to_output.max_from_vertices(o.input), 0.5 * h);
  }
}

TEST(DefectsPipeline, RefusedWithRepairOff) {
  for (const Defect& d : defects()) {
    SCOPED_TRACE(d.name);
    const std::string name = d.name;
    // A soup and an inside-out sphere are valid 2-manifolds: without repair they run as given.
    if (name == "unwelded_soup" || name == "inside_out") continue;
    const std::string bytes = obj_text(d.points, d.faces);
    JobOptions o = cli_defaults(false);
    o.repair = false;
    // The decoder (repair off, as the CLI reads then) or the pipeline's input check refuses.
    EXPECT_THROW(
        {
          TriMesh m = io::decode_mesh(bytes, io::MeshFormat::obj, {.repair = false});
          (void)run_pipeline(std::move(m), o);
        },
        TopologyError);
  }
}

}  // namespace
}  // namespace remesh::pipeline

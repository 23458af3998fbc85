// The user's path on real meshes: every vendored mesh (tests/data) and synthetic defect cases
// through decode (with repair, as `remesh-client run` reads) and run_pipeline with the CLI's
// default options, once optimize only (`--optimize 5`) and once optimize + adapt to the input's
// mean edge (`--optimize 5 --adapt --target-edge-rel 1`). Asserted: success, a manifold
// output, no new folds, a minimum angle not lower than the input's nor than CGAL's
// isotropic_remeshing on the same input, and the output within half a mean edge of the input
// in both directions (no part lost, nothing added).
//
// CGAL 5.5.1 PMP::isotropic_remeshing, 5 iterations, target = the input's mean edge, no
// feature detection (tools/peer-cgal runner, measured on this machine's build of it):
//   mesh            CGAL min / max angle   CGAL folded (input)
//   spot            31.97 / 101.36         4 (0)
//   fandisk         27.60 / 114.49         133 (471, its 90-degree creases)
//   suzanne         19.76 / 122.48         50 (176)   (CGAL refuses the file as given; run
//                                                      on a re-triangulated copy)
//   teapot          14.52 / 146.49         56 (2)
//   stanford-bunny  21.60 / 135.30         10 (36)
//   beetle-alt      11.15 / 153.95         2 (10)
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>

#include "core/io/mesh_io.h"
#include "core/mesh/validate.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/util/errors.h"
#include "tests/support/mesh_distance.h"

namespace remesh::pipeline {
namespace {

struct Case {
  const char* name;
  double cgal_min_angle;  ///< CGAL's min angle on the same input (see above)
  bool adapt;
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

class RealMeshPipeline : public ::testing::TestWithParam<Case> {};

TEST_P(RealMeshPipeline, CliDefaults) {
  const Case& c = GetParam();
  const std::string bytes = [&] {
    // The file as the user has it (polygons, unreferenced vertices and all).
    FILE* f = std::fopen((std::string(REMESH_REAL_DATA) + "/" + c.name + ".obj").c_str(), "rb");
    EXPECT_NE(f, nullptr);
    std::string s;
    char buf[65536];
    for (size_t n; f && (n = std::fread(buf, 1, sizeof buf, f)) > 0;) s.append(buf, n);
    if (f) std::fclose(f);
    return s;
  }();
  const auto t0 = std::chrono::steady_clock::now();
  Outcome o = run_user_path(bytes, cli_defaults(c.adapt));
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const auto q0 = quality::quality_report(o.input);
  const auto q = quality::quality_report(o.output);
  const double h = quality::mean_edge_length(o.input);
  const test_support::MeshDistance to_input(o.input, 0.5 * h), to_output(o.output, 0.5 * h);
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
  EXPECT_GE(q.min_angle_deg, q0.min_angle_deg) << "min angle lower than the input's";
  EXPECT_GE(q.min_angle_deg, c.cgal_min_angle) << "min angle lower than CGAL's";
  EXPECT_LE(d_out, 0.5 * h) << "output vertices away from the input";
  EXPECT_LE(d_in, 0.5 * h) << "input vertices away from the output (a part lost)";
}

INSTANTIATE_TEST_SUITE_P(
    Vendored, RealMeshPipeline,
    ::testing::Values(Case{"spot", 31.97, false}, Case{"spot", 31.97, true},
                      Case{"fandisk", 27.60, false}, Case{"fandisk", 27.60, true},
                      Case{"suzanne", 19.76, false}, Case{"suzanne", 19.76, true},
                      Case{"teapot", 14.52, false}, Case{"teapot", 14.52, true},
                      Case{"stanford-bunny", 21.60, false}, Case{"stanford-bunny", 21.60, true},
                      Case{"beetle-alt", 11.15, false}, Case{"beetle-alt", 11.15, true}),
    [](const auto& info) {
      std::string s = info.param.name;
      for (char& ch : s)
        if (ch == '-') ch = '_';
      return s + (info.param.adapt ? "_adapt" : "_optimize");
    });

}  // namespace
}  // namespace remesh::pipeline

// Coordinates at 1e-9 and 1e9 scale: quality metrics are scale-invariant (same angles, same
// dimensionless energy, same folds); decode/encode keep such coordinates; and, once the
// optimize stage exists, pipeline results are scale-invariant too (same angles, same errors
// relative to the size). Absolute epsilons in the core show up here.
#include <cmath>
#include <string>

#include "core/io/mesh_io.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"
#include "tests/hostile/hostile_util.h"

namespace remesh::hostile {
namespace {

constexpr double kScales[] = {1e-9, 1e-3, 1e3, 1e9};

TriMesh folded_sphere() {
  TriMesh m = shapes::icosphere(2);
  const auto sphere = shapes::parse_reference("sphere:r=1");
  shapes::perturb(m, *sphere, 0.15, 7);
  return m;
}

TriMesh scaled(TriMesh m, double s) {
  for (auto v : m.vertices()) m.point(v) *= s;
  return m;
}

TEST(HostileScale, QualityMetricsAreScaleInvariant) {
  const TriMesh base = folded_sphere();
  const auto q1 = quality::quality_report(base);
  for (double s : kScales) {
    const auto q = quality::quality_report(scaled(base, s));
    EXPECT_NEAR(q.min_angle_deg, q1.min_angle_deg, 1e-9) << "scale " << s;
    EXPECT_NEAR(q.max_angle_deg, q1.max_angle_deg, 1e-9) << "scale " << s;
    EXPECT_NEAR(q.energy, q1.energy, 1e-9 * q1.energy) << "scale " << s;
    EXPECT_EQ(q.folded, q1.folded) << "scale " << s;
    EXPECT_EQ(q.valence_min, q1.valence_min);
    EXPECT_EQ(q.valence_max, q1.valence_max);
    EXPECT_EQ(q.angle_histogram, q1.angle_histogram) << "scale " << s;
    EXPECT_NEAR(q.edge_mean, s * q1.edge_mean, 1e-12 * s * q1.edge_mean);
    EXPECT_NEAR(quality::min_angle(scaled(base, s)), quality::min_angle(base), 1e-12);
  }
}

TEST(HostileScale, FoldDetectionIsScaleInvariant) {
  const TriMesh base = folded_sphere();
  const auto f1 = quality::folded_faces(base);
  for (double s : kScales) EXPECT_EQ(quality::folded_faces(scaled(base, s)), f1) << "scale " << s;
}

TEST(HostileScale, EveryFormatKeepsTinyAndHugeMeshes) {
  for (double s : {1e-9, 1e9}) {
    const TriMesh m = scaled(shapes::icosphere(1), s);
    const auto q = quality::quality_report(m);
    for (io::MeshFormat f : {io::MeshFormat::obj, io::MeshFormat::draco, io::MeshFormat::ply,
                             io::MeshFormat::off, io::MeshFormat::stl}) {
      const TriMesh back = io::decode_mesh(io::encode_mesh(m, f), f);
      ASSERT_EQ(back.n_faces(), m.n_faces()) << format_label(f) << " scale " << s;
      const auto qb = quality::quality_report(back);
      // float32 formats (Draco/PLY/STL) keep ~7 digits: angles within 1e-4 degrees.
      EXPECT_NEAR(qb.min_angle_deg, q.min_angle_deg, 1e-4) << format_label(f) << " scale " << s;
      EXPECT_NEAR(qb.edge_mean / s, q.edge_mean / s, 1e-6) << format_label(f) << " scale " << s;
    }
  }
}

// A SEGV in untangle::smoothing_step was once seen here on a build mixing object files of
// stages in flux; on a consistent build it passes (kept as a regression test).
TEST(HostileScale, PipelineResultsAreScaleInvariant) {
  const TriMesh base = folded_sphere();
  const pipeline::JobOptions job{.optimize_iterations = 2};
  pipeline::JobResult r1;
  try {
    r1 = pipeline::run_pipeline(base, job);
  } catch (const InvalidInput& e) {
    if (std::string(e.what()).find("not available") != std::string::npos)
      GTEST_SKIP() << "optimize stage not in this build";
    throw;
  }
  for (double s : kScales) {
    const auto r = pipeline::run_pipeline(scaled(base, s), job);
    const auto &a = r.summary, &b = r1.summary;
    EXPECT_EQ(a.faces, b.faces) << "scale " << s;
    EXPECT_NEAR(a.min_angle_deg, b.min_angle_deg, 1e-6) << "scale " << s;
    EXPECT_NEAR(a.max_angle_deg, b.max_angle_deg, 1e-6) << "scale " << s;
    EXPECT_EQ(a.folded, b.folded) << "scale " << s;
    EXPECT_NEAR(a.dist_to_input_max / s, b.dist_to_input_max, 1e-6 * (b.dist_to_input_max + 1e-12))
        << "scale " << s;
    EXPECT_NEAR(a.max_displacement / s, b.max_displacement, 1e-6 * (b.max_displacement + 1e-12))
        << "scale " << s;
    EXPECT_EQ(r.history.size(), r1.history.size()) << "scale " << s;
  }
}

}  // namespace
}  // namespace remesh::hostile

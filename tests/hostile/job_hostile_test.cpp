// Hostile job options and hostile meshes at the pipeline: out-of-range degree, negative and
// absurd iteration counts, absurd target edge lengths and evolve times, bad enum strings and
// reference specs; non-manifold / non-finite meshes handed to run_pipeline directly.
#include <cmath>
#include <limits>
#include <string>

#include "core/mesh/validate.h"
#include "core/pipeline/pipeline.h"
#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"
#include "tests/hostile/hostile_util.h"

namespace remesh::hostile {
namespace {

using pipeline::JobOptions;
using pipeline::validate_options;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(HostileOptions, DegreeOutOfRangeNamesDegree) {
  for (int d : {0, -1, 7, 100, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()})
    expect_throws<InvalidInput>([&] { validate_options({.degree = d}); },
                                {"degree", std::to_string(d), "1..6"});
  for (int d = 1; d <= 6; ++d) EXPECT_NO_THROW(validate_options({.degree = d}));
}

TEST(HostileOptions, NegativeAndAbsurdIterationCounts) {
  for (int n : {-1, -1000, std::numeric_limits<int>::min()})
    expect_throws<InvalidInput>([&] { validate_options({.optimize_iterations = n}); },
                                {"optimize", std::to_string(n)});
  expect_throws<InvalidInput>(
      [&] { validate_options({.optimize_iterations = std::numeric_limits<int>::max()}); },
      {"optimize", "limit"});
  expect_throws<InvalidInput>([&] { validate_options({.max_iterations = 0}); }, {"max_iterations"});
  expect_throws<InvalidInput>([&] { validate_options({.adapt_every = 0}); }, {"adapt_every"});
  expect_throws<InvalidInput>([&] { validate_options({.adapt_every = -5}); }, {"adapt_every"});
}

TEST(HostileOptions, AbsurdTargetEdgeLengthsNameTheParameter) {
  for (double h : {-1.0, -1e-300, kInf, -kInf, kNaN})
    expect_throws<InvalidInput>([&] { validate_options({.adapt = true, .target_edge = h}); },
                                {"target_edge"});
  for (double f : {-1.0, kNaN, kInf, 1e-9, 1e-4, 1e4, 1e300})
    expect_throws<InvalidInput>([&] { validate_options({.adapt = true, .target_edge_rel = f}); },
                                {"target_edge_rel"});
  expect_throws<InvalidInput>(
      [&] { validate_options({.adapt = true, .target_edge = 0.1, .target_edge_rel = 1}); },
      {"target_edge", "target_edge_rel"});
  expect_throws<InvalidInput>([&] { validate_options({.adapt = true}); }, {"adapt"});
}

TEST(HostileOptions, EvolveTimeAndStep) {
  for (double t : {-1.0, kNaN, kInf})
    expect_throws<InvalidInput>([&] { validate_options({.evolve_time = t}); }, {"evolve"});
  for (double dt : {-1e-3, kNaN, kInf})
    expect_throws<InvalidInput>([&] { validate_options({.evolve_time = 1, .evolve_dt = dt}); },
                                {"dt"});
}

TEST(HostileOptions, EnumStringsNameTheOption) {
  for (const char* s : {"", "WALF", "walf ", "cubic", "\xff\xfe"})
    expect_throws<InvalidInput>([&] { pipeline::parse_projection(s); }, {"projection"});
  for (const char* s : {"quartic", "Cubic", "2", "quadratic\n"})
    expect_throws<InvalidInput>([&] { pipeline::parse_refine(s); }, {"refine"});
}

TEST(HostileOptions, BadReferenceSpecsNameTheBadPart) {
  // Each spec is refused with InvalidInput; the message quotes the offending piece.
  const std::pair<const char*, const char*> cases[] = {
      {"bogus:x=1", "bogus"},          {"sphere:r=-1", "r"},        {"sphere:r=0", "r"},
      {"sphere:r=nan", "r"},           {"sphere:r=inf", "r"},       {"sphere:r=1e400", "r"},
      {"sphere:q=1", "q"},             {"sphere:r=", "r"},          {"sphere:r=1x", "r"},
      {"torus:R=1,r=2", "r"},          {"torus:R=-1,r=0.3", "R"},   {"ellipsoid:a=0,b=1,c=1", "a"},
      {"harmonic:eps=nan", "eps"},     {"sphere:r=1,r=2", "r"}};
  for (const auto& c : cases) {
    const char* spec = c.first;
    expect_throws<InvalidInput>([&] { shapes::parse_reference(spec); }, {c.second});
  }
  const std::string huge(100000, 'x');
  expect_throws<InvalidInput>([&] { shapes::parse_reference(huge); }, {});
}

// Regression: validate_options once accepted "bogus:x=1" (the server queued the job and it
// failed only when a stage needed the surface); it now parses the reference spec.
TEST(HostileOptions, ValidateOptionsRejectsBadReferenceSpec) {
  // The reference spec is part of the job; a bad one must be refused up front (naming
  // "reference"), not when the first metrics are computed.
  expect_throws<InvalidInput>([&] { validate_options({.reference = "bogus:x=1"}); },
                              {"reference"});
}

// ---- hostile meshes handed to the pipeline directly ------------------------------------------

TriMesh bowtie() {
  TriMesh m;
  const VertexHandle c = m.add_vertex({0, 0, 0});
  const VertexHandle a = m.add_vertex({1, 0, 0}), b = m.add_vertex({1, 1, 0});
  const VertexHandle d = m.add_vertex({-1, 0, 0}), e = m.add_vertex({-1, -1, 0});
  m.add_face(c, a, b);
  m.add_face(c, d, e);
  return m;
}

bool stage_unavailable(const std::string& msg) { return msg.find("not available") != std::string::npos; }

TEST(HostilePipeline, NoFacesIsInvalidInput) {
  TriMesh m;
  m.add_vertex({0, 0, 0});
  expect_throws<InvalidInput>([&] { pipeline::run_pipeline(m, {}); }, {"faces"});
}

TEST(HostilePipeline, NonFinitePointIsRefusedNamingTheVertex) {
  TriMesh m = shapes::icosphere(1);
  m.point(VertexHandle(7)) = Vec3(kNaN, 0, 0);
  expect_throws<InvalidInput>([&] { pipeline::run_pipeline(m, {}); }, {"vertex 7"});
}

TEST(HostilePipeline, NonManifoldVertexIsRefusedNamingTheVertex) {
  expect_throws<TopologyError>([&] { pipeline::run_pipeline(bowtie(), {}); }, {"vertex 0"});
}

TEST(HostilePipeline, AbsurdlySmallTargetEdgeIsRefusedQuickly) {
  // h = 1e-7 on a unit sphere asks for ~1e15 triangles: refuse (LimitExceeded naming the
  // predicted size or InvalidInput naming target_edge) instead of splitting until OOM.
  const auto t0 = std::chrono::steady_clock::now();
  try {
    pipeline::run_pipeline(shapes::icosphere(2), {.adapt = true, .target_edge = 1e-7});
    ADD_FAILURE() << "an adapt job asking for ~1e15 triangles ran to completion";
  } catch (const LimitExceeded&) {
  } catch (const InvalidInput& e) {
    if (stage_unavailable(e.what())) GTEST_SKIP() << "adapt stage not in this build";
    EXPECT_THAT(e.what(), ::testing::HasSubstr("target_edge"));
  }
  EXPECT_LT(seconds_since(t0), 5.0);
}

// Regression: the refusal printed h = 1e-9 as "0.000000" and cast the predicted vertex count
// (~1e19 on this mesh) to int64_t, undefined behaviour that printed -9223372036854775808.
TEST(HostilePipeline, AbsurdTargetEdgeMessageNamesTheLengthAndTheSize) {
  try {
    pipeline::run_pipeline(shapes::icosphere(2), {.adapt = true, .target_edge = 1e-9});
    ADD_FAILURE() << "an adapt job asking for ~1e19 vertices ran";
  } catch (const LimitExceeded& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("target_edge: 1e-09 would make about "));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("e+1"));
    EXPECT_THAT(e.what(), ::testing::Not(::testing::HasSubstr("about -")));
  } catch (const InvalidInput& e) {
    if (stage_unavailable(e.what())) GTEST_SKIP() << "adapt stage not in this build";
    ADD_FAILURE() << e.what();
  }
  try {
    pipeline::run_pipeline(shapes::icosphere(2), {.evolve_time = 1e300, .evolve_dt = 1e-300,
                                                  .max_iterations = 100});
    ADD_FAILURE() << "1e600 evolve steps ran";
  } catch (const LimitExceeded& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("evolve to t = 1e+300 with dt = 1e-300"));
    EXPECT_LT(std::string_view(e.what()).size(), 200u) << e.what();
  } catch (const InvalidInput& e) {
    if (stage_unavailable(e.what())) GTEST_SKIP() << "evolve stage not in this build";
    ADD_FAILURE() << e.what();
  }
}

// Regression: evolve with dt = 1e-300 once ran unbounded; time steps now count against
// max_iterations and a given dt is checked up front.
TEST(HostilePipeline, AbsurdEvolveTimeIsRefusedByTheIterationLimit) {
  const auto t0 = std::chrono::steady_clock::now();
  try {
    pipeline::run_pipeline(shapes::icosphere(2), {.evolve_time = 1e300, .evolve_dt = 1e-300,
                                                  .max_iterations = 100});
    ADD_FAILURE() << "1e600 evolve steps ran to completion";
  } catch (const LimitExceeded& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("max_iterations"));
  } catch (const InvalidInput& e) {
    if (stage_unavailable(e.what())) GTEST_SKIP() << "evolve stage not in this build";
    EXPECT_THAT(e.what(), ::testing::AnyOf(::testing::HasSubstr("evolve"), ::testing::HasSubstr("dt")));
  }
  EXPECT_LT(seconds_since(t0), 5.0);
}

TEST(HostilePipeline, CancelledBeforeStart) {
  CancelToken cancel;
  cancel.cancel();
  expect_throws<Cancelled>([&] { pipeline::run_pipeline(shapes::icosphere(1), {}, {}, &cancel); });
}

}  // namespace
}  // namespace remesh::hostile

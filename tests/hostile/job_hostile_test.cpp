// Hostile job options and hostile meshes at the pipeline: out-of-range degree, negative and
// absurd iteration counts, absurd target edge lengths and evolve times, bad enum strings and
// reference specs; non-manifold / non-finite meshes handed to run_pipeline directly.
#include <cmath>
#include <limits>
#include <string>

#include "core/io/mesh_io.h"
#include "core/mesh/validate.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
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
  // With repair off (--repair off); by default the repair stage splits it.
  expect_throws<TopologyError>([&] { pipeline::run_pipeline(bowtie(), {.repair = false}); },
                               {"vertex 0"});
  const auto r = pipeline::run_pipeline(bowtie(), {});
  EXPECT_EQ(r.mesh.n_vertices(), bowtie().n_vertices() + 1);
  EXPECT_EQ(r.history.front().repaired, 1);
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

// Regression (found by pipeline_fuzz): a perturbed 26-vertex lat-long ellipsoid (scale 1000,
// 4 folded triangles) with degree 6 and linear projection. The untangle stage diverged (24 folds
// and 1e-14 degree slivers after its 50 iterations) and returned its last state; it now keeps
// the best state seen, so one optimize job never ends with more folds than its input.
TEST(HostilePipeline, DivergingUntangleKeepsItsBestState) {
  const std::string obj = R"(v 15.420912012364834 -17.39590448447711 543.4606811060077
v 192.8068678735258 -19.442818369702366 527.5579514670786
v -103.87026868709508 161.253090381649 533.4622683645711
v -136.67521755481945 -153.90026216283897 530.546518775821
v 384.9767618006623 -7.615738243597367 476.7012282778125
v -223.494438297894 409.02551926714426 483.8027440744571
v -205.68282676683415 -360.2697471714209 496.19305471708014
v 578.6312692751552 0.5288610991470383 375.89530265589855
v -346.5691246989826 598.9645010385932 397.1645090853749
v -347.7177035246151 -601.2496558754746 395.90643345765596
v 764.2129043823609 20.390483587345148 162.49651728367056
v -480.3601465320167 835.7815991579275 169.34876079266834
v -514.9724130646911 -808.5251411748062 152.0222645793477
v 774.7814086170147 -17.697012678184002 -137.6093330606617
v -486.8793922652769 829.9445794574715 -167.3592290647664
v -467.8663623614237 -863.1866459984835 -153.08295553460272
v 602.5675727293 -3.169555604191542 -358.1492754945492
v -322.5982398320191 630.8691293291541 -395.1075500200411
v -356.0261088608936 -583.7429978348838 -398.51825061751424
v 374.35810731404354 -1.361035951191704 -480.59465176191355
v -209.0916850525736 362.2089571847538 -495.2112746481294
v -217.23086493203786 -372.6275534507336 -491.8089846876025
v 200.2801261323874 15.394697686025879 -526.3046555935209
v -107.42516282926344 154.20853676304336 -533.616694100344
v -71.68462942361481 -160.33877668791382 -535.9593206296485
v 23.927980476285253 19.202443016121222 -543.3048097161344
f 1 2 3
f 1 3 4
f 1 4 2
f 2 5 6
f 2 6 3
f 3 6 7
f 3 7 4
f 4 7 5
f 4 5 2
f 5 8 9
f 5 9 6
f 6 9 10
f 6 10 7
f 7 10 8
f 7 8 5
f 8 11 12
f 8 12 9
f 9 12 13
f 9 13 10
f 10 13 11
f 10 11 8
f 11 14 15
f 11 15 12
f 12 15 16
f 12 16 13
f 13 16 14
f 13 14 11
f 14 17 18
f 14 18 15
f 15 18 19
f 15 19 16
f 16 19 17
f 16 17 14
f 17 20 21
f 17 21 18
f 18 21 22
f 18 22 19
f 19 22 20
f 19 20 17
f 20 23 24
f 20 24 21
f 21 24 25
f 21 25 22
f 22 25 23
f 22 23 20
f 23 26 24
f 24 26 25
f 25 26 23
)";
  const TriMesh input = io::decode_mesh(obj, io::MeshFormat::obj);
  const int64_t folded_before = quality::count_folded(input);
  ASSERT_EQ(folded_before, 4);
  const auto r = pipeline::run_pipeline(
      input, {.optimize_iterations = 1, .degree = 6, .projection = pipeline::Projection::linear});
  TriMesh out = r.mesh;
  if (out.has_vertex_status() || out.has_face_status()) out.garbage_collection();
  EXPECT_TRUE(validate(out).ok()) << validate(out).summary();
  EXPECT_LE(quality::count_folded(out), folded_before);
  EXPECT_GT(quality::min_angle(out) * 180.0 / M_PI, 1e-3);
  EXPECT_EQ(out.n_vertices(), input.n_vertices());
}

// Regression (found by pipeline_fuzz): a 30-vertex lat-long ellipsoid (scale 0.01, valence-14
// poles, no fold) at degree 1 with linear projection; one optimize iteration's variational step
// folded a triangle against its neighbourhood. The step's new folds are now put back.
TEST(HostilePipeline, OptimizeStepAddsNoFoldOnACoarseEllipsoid) {
  const std::string obj = R"(v -1.5336333058361816e-16 -6.899632026081792e-16 0.019973
v 0.007439749547939142 -8.43251428979575e-16 0.004295341404206239
v 0.007156918335578562 0.0034465902192931954 0.00458622808714242
v 0.005982559543559305 0.007501892385329856 0.005539837785029022
v 0.0026861248975149684 0.011768682126363462 0.006969388924825274
v -0.0026861248975144966 0.011768682126363728 0.0069693889248255494
v -0.005982559543559741 0.007501892385328846 0.00553983778502876
v -0.007156918335578663 0.0034465902192928784 0.004586228087141855
v -0.007439749547939165 -3.2679938262207555e-16 0.004295341404205966
v -0.007156918335578822 -0.0034465902192924026 0.004586228087140938
v -0.00598255954355958 -0.00750189238532924 0.00553983778502879
v -0.0026861248975142012 -0.011768682126363866 0.006969388924825821
v 0.0026861248975146865 -0.011768682126363837 0.006969388924824645
v 0.005982559543559438 -0.007501892385329235 0.00553983778502986
v 0.007156918335578604 -0.0034465902192928138 0.004586228087142592
v 0.007439749547939187 -5.092384973926591e-16 -0.004295341404205707
v 0.007156918335578675 0.0034465902192928125 -0.004586228087141829
v 0.005982559543559496 0.007501892385329264 -0.005539837785029342
v 0.002686124897513954 0.01176868212636426 -0.006969388924825028
v -0.0026861248975145924 0.011768682126363674 -0.006969388924825486
v -0.005982559543559653 0.007501892385328994 -0.005539837785028972
v -0.007156918335578503 0.0034465902192938533 -0.004586228087141976
v -0.007439749547939107 6.092697700637893e-17 -0.0042953414042066485
v -0.007156918335578707 -0.003446590219292614 -0.004586228087141815
v -0.005982559543559467 -0.00750189238532942 -0.005539837785029102
v -0.002686124897514384 -0.011768682126363943 -0.006969388924825055
v 0.0026861248975144233 -0.011768682126363722 -0.006969388924825759
v 0.005982559543559524 -0.0075018923853293965 -0.005539837785028746
v 0.007156918335578637 -0.0034465902192926164 -0.00458622808714257
v -6.8264173455393e-16 -9.831618999226483e-16 -0.019973
f 1 2 3
f 1 3 4
f 1 4 5
f 1 5 6
f 1 6 7
f 1 7 8
f 1 8 9
f 1 9 10
f 1 10 11
f 1 11 12
f 1 12 13
f 1 13 14
f 1 14 15
f 1 15 2
f 2 16 17
f 2 17 3
f 3 17 18
f 3 18 4
f 4 18 19
f 4 19 5
f 5 19 20
f 5 20 6
f 6 20 21
f 6 21 7
f 7 21 22
f 7 22 8
f 8 22 23
f 8 23 9
f 9 23 24
f 9 24 10
f 10 24 25
f 10 25 11
f 11 25 26
f 11 26 12
f 12 26 27
f 12 27 13
f 13 27 28
f 13 28 14
f 14 28 29
f 14 29 15
f 15 29 16
f 15 16 2
f 16 30 17
f 17 30 18
f 18 30 19
f 19 30 20
f 20 30 21
f 21 30 22
f 22 30 23
f 23 30 24
f 24 30 25
f 25 30 26
f 26 30 27
f 27 30 28
f 28 30 29
f 29 30 16
)";
  const TriMesh input = io::decode_mesh(obj, io::MeshFormat::obj);
  ASSERT_EQ(quality::count_folded(input), 0);
  const auto r = pipeline::run_pipeline(
      input, {.optimize_iterations = 1, .degree = 1, .projection = pipeline::Projection::linear});
  EXPECT_EQ(quality::count_folded(r.mesh), 0);
  EXPECT_TRUE(validate(r.mesh).ok()) << validate(r.mesh).summary();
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

#include "core/pipeline/metrics.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/pipeline/pipeline.h"
#include "core/util/errors.h"

namespace remesh::pipeline {
namespace {

TEST(Metrics, JsonHasEveryFieldAndRoundTripsDoubles) {
  IterationMetrics m;
  m.stage = "optimize";
  m.iteration = 3;
  m.min_angle_deg = 0.1 + 0.2;
  m.energy = std::numeric_limits<double>::infinity();
  auto s = to_json(m);
  EXPECT_NE(s.find("\"stage\":\"optimize\""), std::string::npos);
  EXPECT_NE(s.find("\"min_angle_deg\":0.30000000000000004"), std::string::npos);
  EXPECT_NE(s.find("\"energy\":null"), std::string::npos);
  EXPECT_EQ(s.find("ref_dist_max"), std::string::npos);
  EXPECT_EQ(s.find("self_intersections"), std::string::npos);
  m.self_intersections = 0;
  EXPECT_NE(to_json(m).find("\"folded\":0,\"self_intersections\":0,"), std::string::npos);
  m.self_intersections.reset();
  m.ref = ReferenceMetrics{.ref_dist_max = 1e-9};
  s = to_json(m, "ok", {{"optimize", 0.5, 3}});
  EXPECT_NE(s.find("\"ref_dist_max\":1e-09"), std::string::npos);
  EXPECT_NE(s.find("\"status\":\"ok\""), std::string::npos);
  EXPECT_NE(s.find("\"timings\":[{\"stage\":\"optimize\""), std::string::npos);
}

TEST(Options, RejectsBadValuesNamingTheParameter) {
  auto msg = [](JobOptions o) {
    try {
      validate_options(o);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(msg({.degree = 0}).find("degree"), std::string::npos);
  EXPECT_NE(msg({.degree = 7}).find("degree"), std::string::npos);
  EXPECT_NE(msg({.optimize_iterations = -1}).find("optimize"), std::string::npos);
  EXPECT_NE(msg({.adapt = true}).find("adapt"), std::string::npos);
  EXPECT_NE(msg({.target_edge = -1}).find("target_edge"), std::string::npos);
  EXPECT_EQ(msg({}), "");
  EXPECT_NE(msg({.reference = "bogus:x=1"}).find("bogus"), std::string::npos);
  EXPECT_THROW(parse_projection("cubic"), InvalidInput);
  EXPECT_EQ(parse_projection("walton"), Projection::walton);
}

}  // namespace
}  // namespace remesh::pipeline

// adapt::cover: input vertices the output cut off are taken back by guarded moves of output
// vertices onto them (the pipeline's cover_input; the real-mesh tests measure it on the
// user's path).
#include "core/adapt/cover.h"

#include <gtest/gtest.h>

#include <vector>

#include "core/quality/mesh_distance.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"

namespace remesh::adapt {
namespace {

struct Spike {
  TriMesh input, output;
  VertexHandle tip;
  double h = 0;
};

/// An icosphere (the output) and the same sphere with one vertex pushed out by 0.6 of a mean
/// edge (the input): the output is 0.6 h from that input vertex, every other one on it.
Spike spike() {
  Spike s;
  s.output = shapes::icosphere(3);
  s.input = s.output;
  s.h = quality::mean_edge_length(s.output);
  s.tip = VertexHandle(17);
  const Vec3 p = s.input.point(s.tip);
  s.input.set_point(s.tip, p + 0.6 * s.h * p.normalized());
  return s;
}

double farthest_input_vertex(const Spike& s) {
  return quality::MeshDistance(s.output, 2 * s.h).max_from_vertices(s.input);
}

TEST(Cover, MovesTheNearestVertexOntoAnInputVertexItCutOff) {
  Spike s = spike();
  ASSERT_NEAR(farthest_input_vertex(s), 0.6 * s.h, 0.05 * s.h);
  const double angle_before = quality::min_angle(s.output);
  const auto r = cover(s.output, s.input, {.radius = 0.5 * s.h, .min_angle_deg = 0});
  EXPECT_EQ(r.uncovered_before, 1);
  EXPECT_EQ(r.moved, 1);
  EXPECT_EQ(r.uncovered_after, 0);
  EXPECT_EQ(s.output.point(s.tip), s.input.point(s.tip));
  EXPECT_LT(farthest_input_vertex(s), 1e-12);
  EXPECT_EQ(quality::count_folded(s.output), 0);
  EXPECT_LT(quality::min_angle(s.output), angle_before);  // the spike's triangles are taller
}

TEST(Cover, RefusesAMoveThatWouldMakeAnAngleBelowTheFloor) {
  Spike s = spike();
  const TriMesh before = s.output;
  const double floor_deg = quality::min_angle(s.output) * 180 / M_PI;  // no angle may get worse
  const auto r = cover(s.output, s.input, {.radius = 0.5 * s.h, .min_angle_deg = floor_deg});
  EXPECT_EQ(r.uncovered_before, 1);
  EXPECT_EQ(r.uncovered_after, 1);
  EXPECT_GE(quality::min_angle(s.output) * 180 / M_PI, floor_deg - 1e-9);
  for (auto v : s.output.vertices())
    if (s.output.point(v) != before.point(v))
      ADD_FAILURE() << "vertex " << v.idx() << " moved, below the floor";
}

TEST(Cover, LeavesLockedVerticesAndCoveredInputsAlone) {
  Spike s = spike();
  std::vector<char> locked(s.output.n_vertices(), 0);
  locked[static_cast<size_t>(s.tip.idx())] = 1;
  const Vec3 at = s.output.point(s.tip);
  cover(s.output, s.input, {.radius = 0.5 * s.h, .min_angle_deg = 0, .locked = &locked});
  EXPECT_EQ(s.output.point(s.tip), at);
  // Within the radius: nothing to take back.
  Spike t = spike();
  const auto r = cover(t.output, t.input, {.radius = 0.7 * t.h, .min_angle_deg = 0});
  EXPECT_EQ(r.uncovered_before, 0);
  EXPECT_EQ(r.moved, 0);
}

}  // namespace
}  // namespace remesh::adapt

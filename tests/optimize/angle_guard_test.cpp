// OptimizeOptions::guard_angles_below_deg (the adapt stage's guarded attempt sets 20): after
// the variational step, no triangle's smallest angle is below both its own before the step
// and the guard's angle. Without the guard the same step on the same mesh makes some worse,
// so the property is the guard's, not the step's.
#include <gtest/gtest.h>

#include <algorithm>
#include <utility>
#include <vector>

#include "core/optimize/optimize.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh::optimize {
namespace {

std::vector<double> face_min_angles_deg(const TriMesh& mesh) {
  std::vector<double> r;
  for (auto f : mesh.faces()) r.push_back(quality::face_min_angle(mesh, f) * 180.0 / M_PI);
  return r;
}

/// Faces of a perturbed icosphere whose smallest angle after one step (flips off: the same
/// triangles) is below both its own before and `below_deg`.
int worse_faces(double guard_deg, double below_deg, double amp, int level) {
  const shapes::Sphere sphere;
  TriMesh mesh = shapes::icosphere(level);
  shapes::perturb(mesh, sphere, amp, 11);
  const auto before = face_min_angles_deg(mesh);
  OptimizeOptions o;
  o.valence_flips = o.energy_flips = false;
  o.smoothing_below_deg = 0;  // the variational step, whatever the input's worst angle
  o.guard_angles_below_deg = guard_deg;
  o.threads = 1;
  optimize_iteration(mesh, o);
  const auto after = face_min_angles_deg(mesh);
  int worse = 0;
  for (size_t i = 0; i < after.size(); ++i)
    worse += after[i] < std::min(before[i], below_deg) - 1e-9;
  return worse;
}

TEST(AngleGuard, NoTriangleEndsWorseThanItWasUnderTheGuardsAngle) {
  // Level 4 at 0.1: the intersection guard's half-way moves made 11 triangles worse again
  // before the two guards alternated.
  for (const auto& [level, amp] : {std::pair{3, 0.2}, std::pair{4, 0.1}}) {
    EXPECT_EQ(worse_faces(30, 30, amp, level), 0) << "level " << level << ", amplitude " << amp;
    EXPECT_GT(worse_faces(0, 30, amp, level), 0)
        << "the unguarded step made no triangle worse: the case shows nothing";
  }
}

}  // namespace
}  // namespace remesh::optimize

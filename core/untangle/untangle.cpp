#include "core/untangle/untangle.h"

#include <algorithm>
#include <cmath>

#include "core/optimize/variational_step.h"
#include "core/quality/quality.h"

namespace remesh::untangle {

UntangleIterationResult untangle_iteration(TriMesh& mesh, const UntangleOptions& options) {
  UntangleIterationResult r;
  r.valence_flips =
      ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::valence, .policy = options.flip_policy})
          .flips;
  const auto surface =
      fitting::reconstruct(options.reconstruction, mesh, options.fit, options.threads);
  r.smoothing = smoothing_step(mesh, surface.get(), options.threads, options.locked);
  r.angle_flips =
      ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::angle, .policy = options.flip_policy})
          .flips;
  r.folded = quality::count_folded(mesh);
  r.min_angle_deg = quality::min_angle(mesh) * 180.0 / M_PI;
  r.done = r.folded == 0 && r.min_angle_deg > options.min_angle_deg;
  return r;
}

UntangleResult untangle(TriMesh& mesh, const UntangleOptions& options,
                        const std::function<void(int, const UntangleIterationResult&)>& on_iteration) {
  UntangleResult r;
  r.folded_before = quality::count_folded(mesh);
  r.min_angle_before_deg = quality::min_angle(mesh) * 180.0 / M_PI;
  r.folded_after = r.folded_before;
  r.min_angle_after_deg = r.min_angle_before_deg;
  for (int it = 1; it <= options.max_iterations; ++it) {
    const auto ir = untangle_iteration(mesh, options);
    r.iterations = it;
    r.folded_after = ir.folded;
    r.min_angle_after_deg = ir.min_angle_deg;
    if (on_iteration) on_iteration(it, ir);
    if (ir.done) {
      r.success = true;
      break;
    }
  }
  return r;
}

}  // namespace remesh::untangle

#include "tests/evolve/remesh_hook_support.h"

#include "core/adapt/adapt.h"
#include "core/fitting/surface_fitter.h"
#include "core/ops/edge_flip.h"
#include "core/optimize/step_surface.h"
#include "core/optimize/variational_step.h"

namespace remesh::evolve::testing {

RemeshHook adapt_optimize_hook(const HookOptions& options) {
  return [options](TriMesh& mesh, const RemeshRequest& req) {
    adapt::AdaptOptions ao;
    ao.h = req.h;
    ao.degree = req.degree;
    adapt::adapt(mesh, ao);
    ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::valence});
    fitting::FitOptions fo;
    fo.degree = req.degree;
    for (int it = 0; it < options.optimize_iterations; ++it) {
      const fitting::SurfaceFitter fitter(mesh, fo);
      const optimize::StepSurface surface =
          optimize::make_step_surface(fitter, optimize::ProjectionKind::walf);
      optimize::variational_step(mesh, surface);
    }
    ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::energy});
  };
}

}  // namespace remesh::evolve::testing

#pragma once
/// @file mcf.h
/// Mean-curvature flow dx/dt = M n = Delta_Gamma x as a pipeline stage (docs/ALGORITHMS.md §11):
/// per step the fits and the GFD Laplace-Beltrami operator L^n are built on the current mesh
/// (§11.2) and (I - dt L^n) X^{n+1} = X^n is solved for the three coordinate columns
/// (§11.3); every `adapt_every` steps, or when the quality triggers of §11.4 fire, a
/// caller-supplied remesh hook (adaptation + flips + variational optimization) runs.
///
/// Stability: every step is checked (finite, linear solve converged, no face turned over,
/// no point outside the old bounding sphere: the flow obeys the avoidance principle; for
/// closed meshes the enclosed volume changes by at most max_volume_change). A
/// failed step is discarded and retried with dt halved (up to max_dt_halvings times, the
/// reduced dt is kept); after that SolverError is thrown. The mesh never receives NaNs.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"
#include "core/evolve/evolve_metrics.h"
#include "core/util/cancel.h"

namespace remesh::evolve {

enum class LinearSolver {
  bicgstab_ilut,      ///< BiCGSTAB + incomplete LUT; SparseLU if it fails
  /// BiCGSTAB + Jacobi (default: I - dt L is close to the identity for dt ~ h^2, 2-4
  /// iterations; ILUT's factorisation costs 10x the solve); SparseLU if it fails.
  bicgstab_diagonal,
  sparse_lu,          ///< direct sparse LU (COLAMD ordering)
};

struct EvolveOptions {
  double t_end = 0;         ///< end time (>= 0); 0 = nothing to do
  double dt = 0;            ///< time step; 0 = dt_factor * h_min^2 (h_min of the input)
  double dt_factor = 0.1;   ///< c in the automatic dt = c h_min^2 (§11.3)
  /// The geometric fits of every step: degree 2..6 (the operator needs second derivatives),
  /// mode, normal refinements (§1.1), the §1.7 safeguard (never used for L, §11.2); its
  /// `threads` (0 = the default, resolve_threads) also run the operator's assembly.
  fitting::FitOptions fit;
  bool graph_correction = true;  ///< §11.2 step 2 (false: phi_uu + phi_vv)

  LinearSolver solver = LinearSolver::bicgstab_diagonal;
  double solver_tol = 1e-12;       ///< relative residual (BiCGSTAB)
  int solver_max_iterations = 500;

  // §11.4 remesh triggers (only used when a hook is given).
  int adapt_every = 5;            ///< run the hook every K steps (0 = only on the triggers)
  double h = 0;                   ///< target edge length; 0 = mean edge length of the input
  double trigger_min_angle_deg = 20;  ///< hook when min angle < this (0 = off)
  double trigger_long = 1.5;      ///< hook when the longest edge > this x h (0 = off)
  double trigger_short = 0.267;   ///< hook when the shortest edge < this x h (0 = off)

  /// A step of a closed mesh that changes the enclosed volume by more than this fraction is
  /// retried with dt/2 (accuracy/blow-up guard; 0 = off). Near extinction of a component
  /// this makes the run fail with SolverError instead of silently passing the singularity.
  double max_volume_change = 0.5;
  int max_dt_halvings = 10;  ///< total halvings allowed before SolverError
  int64_t max_steps = 1000000;  ///< LimitExceeded beyond this many steps
  /// Radius r0 of a reference sphere centred at the origin: metrics then carry
  /// radius_err = max_i | |x_i| - sqrt(r0^2 - 4t) |.
  std::optional<double> sphere_radius;
};

/// What the remesh hook is asked to do (§11.4).
struct RemeshRequest {
  int64_t step = 0;  ///< steps done so far
  double time = 0;
  double h = 0;      ///< target edge length
  int degree = 2;    ///< fitting degree for WALF
  std::string reason;  ///< "schedule", "min_angle", "long_edge", "short_edge"
};

/// Adapts/optimizes the mesh in place (topology may change; handles are not preserved).
using RemeshHook = std::function<void(TriMesh&, const RemeshRequest&)>;

/// Per-step report passed to the step callback (after the step and any remeshing).
struct StepReport {
  EvolveMetrics metrics;  ///< time, volume, area, min_edge, radius_err
  int64_t step = 0;                 ///< 1-based step number
  double dt = 0;                    ///< step size used
  int solver_iterations = 0;        ///< max over the 3 columns (0 for SparseLU)
  bool remeshed = false;            ///< the hook ran after this step
  int dt_halvings = 0;              ///< halvings caused by this step
  double min_angle_deg = 0;
  double seconds = 0;               ///< wall time of the step (build + solve + hook)
};
using StepCallback = std::function<void(const StepReport&, const TriMesh&)>;

struct EvolveResult {
  int64_t steps = 0;
  double t = 0;               ///< time reached (= t_end on success)
  double dt_initial = 0, dt_final = 0;
  int dt_halvings = 0;        ///< automatic reductions (failed steps retried)
  int64_t remesh_calls = 0;
  int64_t fallback_rows = 0;  ///< cotangent rows used (summed over steps)
  int64_t lu_fallbacks = 0;   ///< BiCGSTAB failures solved by SparseLU instead
  int max_solver_iterations = 0;
  double seconds_fit = 0, seconds_operator = 0, seconds_solve = 0, seconds_remesh = 0;
  double seconds_total = 0;
  EvolveMetrics final_metrics;
};

/// Volume (divergence theorem), area, shortest edge and, with a sphere radius, the radius
/// error at time t.
EvolveMetrics evolve_metrics(const TriMesh& mesh, double t,
                                       std::optional<double> sphere_radius = std::nullopt);

/// Evolves `mesh` by mean-curvature flow from t = 0 to options.t_end.
/// @param on_step called after every accepted step (optional).
/// @param cancel polled before every step (optional) -> Cancelled.
/// @param hook adaptation/optimization (optional; empty = fixed connectivity).
/// @throws InvalidInput for bad options or mesh (deleted elements, fewer than 4 vertices),
///         SolverError when a step keeps failing after max_dt_halvings reductions (e.g. the
///         surface collapses to a point), LimitExceeded past max_steps, Cancelled.
EvolveResult evolve(TriMesh& mesh, const EvolveOptions& options, const StepCallback& on_step = {},
                    const CancelToken* cancel = nullptr, const RemeshHook& hook = {});

}  // namespace remesh::evolve

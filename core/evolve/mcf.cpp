#include "core/evolve/mcf.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseLU>

#include "core/evolve/laplace_beltrami.h"
#include "core/quality/quality.h"
#include "core/util/errors.h"

namespace remesh::evolve {

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct EdgeStats {
  double min = 0, max = 0, mean = 0;
};

EdgeStats edge_stats(const TriMesh& mesh) {
  EdgeStats s;
  s.min = std::numeric_limits<double>::infinity();
  double sum = 0;
  int64_t n = 0;
  for (auto e : mesh.edges()) {
    const double l = mesh.calc_edge_length(e);
    s.min = std::min(s.min, l);
    s.max = std::max(s.max, l);
    sum += l;
    ++n;
  }
  if (n == 0) s.min = 0;
  s.mean = n > 0 ? sum / static_cast<double>(n) : 0.0;
  return s;
}

std::vector<std::array<int, 3>> face_indices(const TriMesh& mesh) {
  std::vector<std::array<int, 3>> faces;
  faces.reserve(mesh.n_faces());
  for (auto f : mesh.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) t[k++] = v.idx();
    faces.push_back(t);
  }
  return faces;
}

void validate(const TriMesh& mesh, const EvolveOptions& o) {
  auto bad = [](const std::string& what) { throw InvalidInput("evolve: " + what); };
  if (!std::isfinite(o.t_end) || o.t_end < 0) bad("t_end must be finite and >= 0");
  if (!std::isfinite(o.dt) || o.dt < 0) bad("dt must be finite and >= 0 (0 = automatic)");
  if (!std::isfinite(o.dt_factor) || o.dt_factor <= 0) bad("dt_factor must be > 0");
  if (o.fit.degree < 2 || o.fit.degree > 6)
    bad("degree = " + std::to_string(o.fit.degree) + " is outside 2..6 (the Laplace-Beltrami "
        "operator needs second derivatives)");
  if (o.adapt_every < 0) bad("adapt_every must be >= 0");
  if (!std::isfinite(o.h) || o.h < 0) bad("h must be finite and >= 0");
  if (!(o.solver_tol > 0) || o.solver_max_iterations < 1) bad("bad solver tolerance/iterations");
  if (o.max_dt_halvings < 0) bad("max_dt_halvings must be >= 0");
  if (!(o.max_volume_change >= 0)) bad("max_volume_change must be >= 0");
  if (o.sphere_radius && !(*o.sphere_radius > 0)) bad("sphere_radius must be > 0");
  if (mesh.n_vertices() < 4 || mesh.n_faces() < 4) bad("mesh has fewer than 4 vertices/faces");
  if (mesh.has_vertex_status())
    for (auto v : mesh.all_vertices())
      if (mesh.status(v).deleted())
        bad("mesh has deleted vertices (call garbage_collection first)");
  for (auto v : mesh.vertices())
    if (!mesh.point(v).allFinite()) bad("vertex " + std::to_string(v.idx()) + " is not finite");
}

struct SolveOutcome {
  bool ok = false;
  int iterations = 0;
  bool used_lu = false;
};

// Solves (I - dt L) X = B column by column.
SolveOutcome solve_step(const SparseOperator& L, double dt, const Eigen::MatrixX3d& B,
                        const EvolveOptions& o, Eigen::MatrixX3d& X) {
  const int n = static_cast<int>(L.rows());
  SparseOperator A = -dt * L;
  for (int i = 0; i < n; ++i) A.coeffRef(i, i) += 1.0;  // the diagonal is always stored
  SolveOutcome out;
  auto lu = [&]() {
    Eigen::SparseMatrix<double> Ac = A;
    Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>> s;
    s.compute(Ac);
    if (s.info() != Eigen::Success) return false;
    X = s.solve(B);
    out.used_lu = true;
    return s.info() == Eigen::Success && X.allFinite();
  };
  auto iterative = [&](auto& s) {
    s.setTolerance(o.solver_tol);
    s.setMaxIterations(o.solver_max_iterations);
    s.compute(A);
    if (s.info() != Eigen::Success) return false;
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd x = s.solveWithGuess(B.col(c), B.col(c));
      out.iterations = std::max(out.iterations, static_cast<int>(s.iterations()));
      // BiCGSTAB may stop just above a 1e-12 tolerance by rounding; accept 100x.
      if (!x.allFinite() || (s.info() != Eigen::Success && s.error() > 100 * o.solver_tol))
        return false;
      X.col(c) = x;
    }
    return true;
  };
  X.resize(n, 3);
  if (o.solver == LinearSolver::sparse_lu) {
    out.ok = lu();
  } else if (o.solver == LinearSolver::bicgstab_diagonal) {
    Eigen::BiCGSTAB<SparseOperator, Eigen::DiagonalPreconditioner<double>> s;
    out.ok = iterative(s) || lu();
  } else {
    Eigen::BiCGSTAB<SparseOperator, Eigen::IncompleteLUT<double>> s;
    s.preconditioner().setDroptol(1e-6);
    s.preconditioner().setFillfactor(2);
    out.ok = iterative(s) || lu();
  }
  return out;
}

double volume(const Eigen::MatrixX3d& X, const std::vector<std::array<int, 3>>& faces) {
  double v = 0;
  for (const auto& f : faces) {
    const Vec3 a = X.row(f[0]).transpose(), b = X.row(f[1]).transpose();
    const Vec3 c = X.row(f[2]).transpose();
    v += a.dot(b.cross(c)) / 6.0;
  }
  return v;
}

// Accept a step only if it is finite, keeps the volume change bounded, turns no face over
// and stays (up to tol) inside the bounding sphere of the old positions.

bool step_acceptable(const Eigen::MatrixX3d& Xold, const Eigen::MatrixX3d& Xnew,
                     const std::vector<std::array<int, 3>>& faces, double tol,
                     double max_volume_change) {
  if (!Xnew.allFinite()) return false;
  if (max_volume_change > 0) {
    const double v0 = volume(Xold, faces), v1 = volume(Xnew, faces);
    if (std::abs(v1 - v0) > max_volume_change * std::abs(v0)) return false;
  }
  const Eigen::RowVector3d lo = Xold.colwise().minCoeff(), hi = Xold.colwise().maxCoeff();
  const Eigen::RowVector3d c = 0.5 * (lo + hi);
  const double r_old = (Xold.rowwise() - c).rowwise().norm().maxCoeff();
  const double r_new = (Xnew.rowwise() - c).rowwise().norm().maxCoeff();
  if (r_new > r_old + tol) return false;
  for (const auto& f : faces) {
    const Vec3 a = Xold.row(f[0]), b = Xold.row(f[1]), d = Xold.row(f[2]);
    const Vec3 a2 = Xnew.row(f[0]), b2 = Xnew.row(f[1]), d2 = Xnew.row(f[2]);
    const Vec3 n0 = (b - a).cross(d - a), n1 = (b2 - a2).cross(d2 - a2);
    if (!(n0.dot(n1) > 0)) return false;
  }
  return true;
}

}  // namespace

EvolveMetrics evolve_metrics(const TriMesh& mesh, double t,
                                       std::optional<double> sphere_radius) {
  EvolveMetrics m;
  m.time = t;
  double vol = 0, area = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const Vec3 a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
    vol += a.dot(b.cross(c)) / 6.0;
    area += 0.5 * (b - a).cross(c - a).norm();
  }
  m.volume = vol;
  m.area = area;
  m.min_edge = edge_stats(mesh).min;
  if (sphere_radius) {
    const double r2 = *sphere_radius * *sphere_radius - 4 * t;
    const double r = r2 > 0 ? std::sqrt(r2) : 0.0;
    double err = 0;
    for (auto v : mesh.vertices()) err = std::max(err, std::abs(mesh.point(v).norm() - r));
    m.radius_err = err;
  }
  return m;
}

EvolveResult evolve(TriMesh& mesh, const EvolveOptions& o, const StepCallback& on_step,
                    const CancelToken* cancel, const RemeshHook& hook) {
  validate(mesh, o);
  const auto t_start = Clock::now();
  EvolveResult res;
  const EdgeStats e0 = edge_stats(mesh);
  const double h = o.h > 0 ? o.h : e0.mean;
  double dt = o.dt > 0 ? o.dt : o.dt_factor * e0.min * e0.min;
  if (!(dt > 0)) throw InvalidInput("evolve: automatic dt is 0 (the mesh has a zero-length edge)");
  res.dt_initial = dt;

  const fitting::FitOptions& fo = o.fit;
  LaplaceBeltramiOptions lo;
  lo.graph_correction = o.graph_correction;
  lo.threads = o.fit.threads;

  double t = 0;
  const double t_eps = 1e-12 * std::max(o.t_end, 1.0);
  while (t < o.t_end - t_eps) {
    if (cancel && cancel->is_cancelled()) throw Cancelled("evolve: cancelled at t = " + std::to_string(t));
    if (res.steps >= o.max_steps)
      throw LimitExceeded("evolve: more than " + std::to_string(o.max_steps) + " steps");
    const auto t_step = Clock::now();
    StepReport rep;

    auto t0 = Clock::now();
    const fitting::SurfaceFitter fitter(mesh, fo);
    res.seconds_fit += seconds_since(t0);
    t0 = Clock::now();
    const LaplaceBeltramiResult lb = laplace_beltrami(fitter, lo);
    res.seconds_operator += seconds_since(t0);
    res.fallback_rows += lb.stats.fallback_rows;

    const int n = static_cast<int>(mesh.n_vertices());
    Eigen::MatrixX3d X0(n, 3), X1;
    for (int i = 0; i < n; ++i) X0.row(i) = mesh.point(VertexHandle(i)).transpose();
    const auto faces = face_indices(mesh);
    const double tol = 0.25 * edge_stats(mesh).mean;
    bool closed = true;
    for (auto v : mesh.vertices())
      if (mesh.is_boundary(v)) {
        closed = false;
        break;
      }
    const double max_dv = closed ? o.max_volume_change : 0.0;

    for (;;) {
      double step_dt = std::min(dt, o.t_end - t);
      // Avoid a sliver last step: stretch this one by < 1% instead.
      if (o.t_end - t - step_dt < 0.01 * step_dt) step_dt = o.t_end - t;
      t0 = Clock::now();
      const SolveOutcome so = solve_step(lb.L, step_dt, X0, o, X1);
      res.seconds_solve += seconds_since(t0);
      if (so.used_lu && o.solver != LinearSolver::sparse_lu) ++res.lu_fallbacks;
      if (so.ok && step_acceptable(X0, X1, faces, tol, max_dv)) {
        rep.dt = step_dt;
        rep.solver_iterations = so.iterations;
        break;
      }
      if (res.dt_halvings >= o.max_dt_halvings)
        throw SolverError("evolve: step " + std::to_string(res.steps + 1) + " at t = " +
                          std::to_string(t) + " failed (non-finite, unconverged, folded or "
                          "expanding result) even after " + std::to_string(res.dt_halvings) +
                          " halvings of dt (now " + std::to_string(step_dt) +
                          "); the surface may be collapsing (singularity) or dt = " +
                          std::to_string(res.dt_initial) + " is far too large");
      dt *= 0.5;
      ++res.dt_halvings;
      ++rep.dt_halvings;
    }
    for (int i = 0; i < n; ++i) mesh.set_point(VertexHandle(i), X1.row(i).transpose());
    t += rep.dt;
    ++res.steps;
    res.max_solver_iterations = std::max(res.max_solver_iterations, rep.solver_iterations);

    rep.min_angle_deg = quality::min_angle(mesh) * 180.0 / M_PI;
    if (hook) {
      const EdgeStats es = edge_stats(mesh);
      RemeshRequest req{res.steps, t, h, o.fit.degree, ""};
      if (o.adapt_every > 0 && res.steps % o.adapt_every == 0)
        req.reason = "schedule";
      else if (o.trigger_min_angle_deg > 0 && rep.min_angle_deg < o.trigger_min_angle_deg)
        req.reason = "min_angle";
      else if (o.trigger_long > 0 && es.max > o.trigger_long * h)
        req.reason = "long_edge";
      else if (o.trigger_short > 0 && es.min < o.trigger_short * h)
        req.reason = "short_edge";
      if (!req.reason.empty()) {
        t0 = Clock::now();
        hook(mesh, req);
        mesh.garbage_collection();
        res.seconds_remesh += seconds_since(t0);
        ++res.remesh_calls;
        rep.remeshed = true;
        rep.min_angle_deg = quality::min_angle(mesh) * 180.0 / M_PI;
      }
    }
    rep.step = res.steps;
    rep.metrics = evolve_metrics(mesh, t, o.sphere_radius);
    rep.seconds = seconds_since(t_step);
    if (on_step) on_step(rep, mesh);
  }
  res.t = t;
  res.dt_final = dt;
  res.final_metrics = evolve_metrics(mesh, t, o.sphere_radius);
  res.seconds_total = seconds_since(t_start);
  return res;
}

}  // namespace remesh::evolve

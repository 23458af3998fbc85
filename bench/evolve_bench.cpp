// Mean-curvature-flow benchmark: time per semi-implicit step on icospheres of ~10k and ~160k
// vertices (levels 5 and 7) and an ~100k-vertex lat-long sphere, split into fitting, operator
// assembly and linear solve, for the three linear solvers.
// Usage: evolve_bench [degree=2] [steps=3] [max_vertices=200000]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "core/evolve/mcf.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

int main(int argc, char** argv) {
  using namespace remesh;
  const int degree = argc > 1 ? std::atoi(argv[1]) : 2;
  const int steps = argc > 2 ? std::atoi(argv[2]) : 3;
  const long max_vertices = argc > 3 ? std::atol(argv[3]) : 200000;
  const shapes::Sphere sphere(1.0);
  std::vector<std::pair<std::string, TriMesh>> meshes;
  meshes.emplace_back("icosphere(5)", shapes::icosphere(5, 1.0));
  meshes.emplace_back("latlong(225x448)", shapes::latlong_mesh(sphere, 225, 448));
  meshes.emplace_back("icosphere(7)", shapes::icosphere(7, 1.0));
  const std::pair<evolve::LinearSolver, const char*> solvers[] = {
      {evolve::LinearSolver::bicgstab_ilut, "bicgstab+ilut"},
      {evolve::LinearSolver::bicgstab_diagonal, "bicgstab+jacobi"},
      {evolve::LinearSolver::sparse_lu, "sparse_lu"}};
  std::printf("degree %d, %d steps per run, dt = 0.1 h_min^2\n", degree, steps);
  std::printf("%-18s %8s %-16s %10s %8s %8s %8s %7s %6s\n", "mesh", "vertices", "solver",
              "s/step", "fit", "operator", "solve", "solve%", "iters");
  for (const auto& [name, input] : meshes) {
    if (static_cast<long>(input.n_vertices()) > max_vertices) continue;
    for (const auto& [solver, sname] : solvers) {
      TriMesh mesh = input;
      evolve::EvolveOptions o;
      o.fit.degree = degree;
      o.solver = solver;
      o.dt = 0;  // automatic
      // Run exactly `steps` steps: t_end = steps * dt.
      double hmin = 1e300;
      for (auto e : mesh.edges()) hmin = std::min(hmin, mesh.calc_edge_length(e));
      o.t_end = steps * 0.1 * hmin * hmin;
      const evolve::EvolveResult r = evolve::evolve(mesh, o);
      const double per = r.seconds_total / static_cast<double>(r.steps);
      std::printf("%-18s %8zu %-16s %10.3f %8.3f %8.3f %8.3f %6.1f%% %6d\n", name.c_str(),
                  input.n_vertices(), sname, per, r.seconds_fit / r.steps,
                  r.seconds_operator / r.steps, r.seconds_solve / r.steps,
                  100.0 * r.seconds_solve / r.seconds_total, r.max_solver_iterations);
      std::fflush(stdout);
    }
  }
  return 0;
}

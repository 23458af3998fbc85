// Table 1 of the paper (docs/ALGORITHMS.md §10.6): torus, adapted meshes for h = 0.16, 0.08, 0.04,
// curvature L-inf errors with one degree-4 fit for every placement method.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/adapt/adapt.h"
#include "core/fitting/surface_fitter.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "remesh_loop_support.h"

namespace remesh::adapt {
namespace {

struct Row {
  std::string name;
  fitting::ReconstructionKind kind;
  int degree;
  fitting::ReconstructionFactory factory;  // empty: the loop's for kind and degree
  std::vector<double> err_h, err_k;
  std::vector<size_t> verts;
  // The paper's Table 1 (H errors, K errors) for comparison.
  std::array<double, 3> paper_h, paper_k;
};

double order(double a, double b) { return std::log2(a / b); }

TEST(Table1, TorusCurvatureConvergenceByPlacementMethod) {
  const shapes::Torus torus;
  const std::array<double, 3> hs = {0.16, 0.08, 0.04};
  // Walton's row is the paper's baseline: patches on the mesh's vertex normals
  // (WaltonNormals::mesh). The last row, not in the paper, gives the patches degree-2 fitted
  // normals instead (a hybrid with WALF's fits); it is reported, and only checked against
  // the fact that it converges.
  const fitting::ReconstructionFactory walton_fitted = [](const TriMesh& m) {
    return fitting::make_walton_reconstruction(m, fitting::WaltonNormals::fitted);
  };
  using enum fitting::ReconstructionKind;
  std::vector<Row> rows = {
      {"Linear", linear, 2, {}, {}, {}, {}, {0.6, 0.35, 0.83}, {2.29, 1.64, 3.09}},
      {"Walton's", walton, 2, {}, {}, {}, {}, {0.6, 0.29, 0.21}, {2.27, 1.40, 0.96}},
      {"WALF deg 2", walf, 2, {}, {}, {}, {}, {0.6, 0.27, 0.11}, {2.29, 1.36, 0.52}},
      {"WALF deg 3", walf, 3, {}, {}, {}, {}, {0.54, 0.20, 0.066}, {1.73, 0.86, 0.30}},
      {"WALF deg 4", walf, 4, {}, {}, {}, {}, {0.45, 0.085, 0.0074}, {1.24, 0.28, 0.03}},
      {"Walton+fit", walton, 2, walton_fitted, {}, {}, {}, {NAN, NAN, NAN}, {NAN, NAN, NAN}},
  };
  const auto t0 = std::chrono::steady_clock::now();
  for (double h : hs) {
    const TriMesh start = shapes::marching_mesh(torus, h);
    for (Row& row : rows) {
      TriMesh mesh = start;
      test_support::remesh_loop(
          mesh, {.h = h,
                 .degree = row.degree,
                 .reconstruction = row.kind,
                 .iterations = 3,
                 .short_abs_rel = 0.7,
                 .factory = row.factory});  // absolute shortness as in the pipeline's adapt
                                            // stage (vertex counts 525, 2184, 8709)
      const fitting::SurfaceFitter fit(mesh, {.degree = 4});
      double eh = 0, ek = 0;
      for (VertexHandle v : mesh.vertices()) {
        const fitting::Differential dv = fit.differential(v);
        const Vec3& x = mesh.point(v);
        eh = std::max(eh, std::abs(dv.H - torus.mean_curvature(x)));
        ek = std::max(ek, std::abs(dv.K - torus.gauss_curvature(x)));
      }
      row.err_h.push_back(eh);
      row.err_k.push_back(ek);
      row.verts.push_back(mesh.n_vertices());
    }
  }
  const double secs =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("Table 1 (torus R=1 r=0.3, h = 0.16/0.08/0.04, %.1f s); paper values in []\n", secs);
  std::printf("%-11s %-6s %-22s %-22s %-22s | %-22s %-22s %-22s\n", "method", "", "H mesh 1",
              "H mesh 2", "H mesh 3", "K mesh 1", "K mesh 2", "K mesh 3");
  for (const Row& r : rows) {
    std::printf("%-11s %-6s", r.name.c_str(), "error");
    for (int k = 0; k < 3; ++k) std::printf(" %9.3g [%8.3g]   ", r.err_h[k], r.paper_h[k]);
    std::printf("|");
    for (int k = 0; k < 3; ++k) std::printf(" %9.3g [%8.3g]   ", r.err_k[k], r.paper_k[k]);
    std::printf("\n%-11s %-6s %-22s", "", "order", "   n/a");
    for (int k = 1; k < 3; ++k)
      std::printf(" %9.2f [%8.2f]   ", order(r.err_h[k - 1], r.err_h[k]),
                  order(r.paper_h[k - 1], r.paper_h[k]));
    std::printf("| %-21s", "   n/a");
    for (int k = 1; k < 3; ++k)
      std::printf(" %9.2f [%8.2f]   ", order(r.err_k[k - 1], r.err_k[k]),
                  order(r.paper_k[k - 1], r.paper_k[k]));
    std::printf("\n");
  }
  std::printf("vertices: %zu %zu %zu [paper 544 1896 7528]\n", rows[4].verts[0],
              rows[4].verts[1], rows[4].verts[2]);

  auto last_order_h = [&](int i) { return order(rows[i].err_h[1], rows[i].err_h[2]); };
  auto last_order_k = [&](int i) { return order(rows[i].err_k[1], rows[i].err_k[2]); };
  // Linear does not converge: no net decrease of the error from the coarsest to the finest
  // mesh (the paper's row: 0.6 -> 0.83 for H, 2.29 -> 3.09 for K).
  EXPECT_GE(rows[0].err_h[2], rows[0].err_h[0]) << "Linear should not converge (H)";
  EXPECT_GE(rows[0].err_k[2], rows[0].err_k[0]) << "Linear should not converge (K)";
  // Walton's order stays below 1.2 on every step (the paper: 1.05 and 0.47 for H, 0.70 and
  // 0.54 for K). With mesh normals the patches are second-order accurate, so the curvatures
  // do not converge at all; Walton still ends closer than Linear (the paper's ordering).
  for (int k = 1; k < 3; ++k) {
    EXPECT_LT(order(rows[1].err_h[k - 1], rows[1].err_h[k]), 1.2) << "Walton H, step " << k;
    EXPECT_LT(order(rows[1].err_k[k - 1], rows[1].err_k[k]), 1.2) << "Walton K, step " << k;
  }
  EXPECT_LT(rows[1].err_h[2], rows[0].err_h[2]) << "Walton ends closer than Linear (H)";
  // With fitted normals the patches are third-order accurate and the curvatures converge,
  // at about the rate of a degree-2 WALF or faster (measured H orders 1.83 / 1.56).
  EXPECT_LT(rows[5].err_h[2], 0.5 * rows[5].err_h[0]) << "Walton with fitted normals converges";
  // WALF orders increase with degree (last step) and degree 4 reaches >= 2.5.
  EXPECT_LT(last_order_h(2), last_order_h(3));
  EXPECT_LT(last_order_h(3), last_order_h(4));
  EXPECT_LT(last_order_k(2), last_order_k(3));
  EXPECT_LT(last_order_k(3), last_order_k(4));
  EXPECT_GE(last_order_h(4), 2.5);
  EXPECT_GE(last_order_k(4), 2.5);
}

}  // namespace
}  // namespace remesh::adapt

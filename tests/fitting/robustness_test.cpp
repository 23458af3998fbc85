// Robustness (never NaN, never crash, degree reductions reported) and thread safety.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "core/fitting/surface_fitter.h"
#include "tests/fitting/test_meshes.h"

namespace remesh::fitting {
namespace {

using testing::hex_patch;

// Every fit, normal, differential and projection is finite.
void expect_finite(const TriMesh& mesh, const SurfaceFitter& S, const char* what) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> U(-1, 1);
  const double h = S.mean_edge_length();
  int bad = 0;
  for (auto v : mesh.vertices()) {
    const VertexFit& f = S.fit(v);
    for (double c : f.coeffs) bad += !std::isfinite(c);
    bad += !f.w.allFinite() || !f.t1.allFinite() || !S.normal(v).allFinite();
    const Differential D = S.differential(v);
    bad += !std::isfinite(D.H) || !std::isfinite(D.K) || !std::isfinite(D.k1) ||
           !D.normal.allFinite() || !D.d1.allFinite() || !D.d2.allFinite();
    const Vec3 p = mesh.point(v) + 0.3 * h * Vec3(U(rng), U(rng), U(rng));
    bad += !S.project(v, p).allFinite() || !S.project_linear(v, p).allFinite();
  }
  for (auto f : mesh.faces()) bad += !S.evaluate(f, Eigen::Vector3d(0.2, 0.3, 0.5)).allFinite();
  EXPECT_EQ(bad, 0) << what;
}

void report(const char* what, int d, const FitStats& s) {
  std::printf("  %-22s d=%d  vertices %lld  degree_reduced %lld  too_coarse %lld  min degree %d\n",
              what, d, static_cast<long long>(s.vertices), static_cast<long long>(s.degree_reduced),
              static_cast<long long>(s.too_coarse), s.min_degree_used);
}

TEST(Robustness, TinyMeshes) {
  const std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const TriMesh tri = mesh_from_arrays({p[0], p[1], p[2]}, {{0, 1, 2}});
  const TriMesh quad = mesh_from_arrays({p[0], p[1], p[2], {1, 1, 0.1}}, {{0, 1, 2}, {1, 3, 2}});
  const TriMesh tet = mesh_from_arrays(p, {{0, 2, 1}, {0, 1, 3}, {1, 2, 3}, {0, 3, 2}});
  for (int d = 1; d <= 6; ++d) {
    for (const TriMesh* m : {&tri, &quad, &tet}) {
      const SurfaceFitter S(*m, {.degree = d});
      expect_finite(*m, S, "tiny");
      if (d >= 2) {
        EXPECT_EQ(S.stats().degree_reduced, S.stats().vertices);
      }
    }
  }
  report("tetrahedron", 6, SurfaceFitter(tet, {.degree = 6}).stats());
}

TEST(Robustness, NearlyCollinearStrip) {
  // Two rows of points 1e-9 apart: every stencil is (numerically) collinear.
  std::vector<Vec3> p;
  std::vector<std::array<int, 3>> f;
  const int n = 30;
  for (int i = 0; i < n; ++i) {
    p.emplace_back(0.1 * i, 0, 0.01 * std::sin(i));
    p.emplace_back(0.1 * i, 1e-9, 0.01 * std::sin(i));
  }
  for (int i = 0; i + 1 < n; ++i) {
    f.push_back({2 * i, 2 * i + 2, 2 * i + 1});
    f.push_back({2 * i + 1, 2 * i + 2, 2 * i + 3});
  }
  const TriMesh mesh = mesh_from_arrays(p, f);
  for (int d = 1; d <= 6; ++d) {
    const SurfaceFitter S(mesh, {.degree = d});
    expect_finite(mesh, S, "strip");
    // column scaling resolves the 1e-9 width at d = 1; higher degrees are rank deficient
    int reduced = 0;
    for (auto v : mesh.vertices()) reduced += S.fit(v).degree_used < d;
    EXPECT_EQ(S.stats().degree_reduced, reduced);
    if (d >= 2) {
      EXPECT_GT(reduced, 0) << d;
    }
    if (d == 3) report("thin strip", d, S.stats());
  }
  // Exactly collinear vertices (all triangles degenerate): flat fits, no NaN.
  std::vector<Vec3> q;
  for (int i = 0; i < n; ++i) {
    q.emplace_back(0.1 * i, 0, 0);
    q.emplace_back(0.1 * i + 0.05, 0, 0);
  }
  const TriMesh line = mesh_from_arrays(q, f);
  for (int d = 1; d <= 6; ++d) {
    const SurfaceFitter S(line, {.degree = d});
    expect_finite(line, S, "collinear");
    EXPECT_EQ(S.stats().degree_reduced, S.stats().vertices) << d;
    EXPECT_EQ(S.stats().min_degree_used, 0) << d;
    if (d == 3) report("collinear line", d, S.stats());
  }
}

TEST(Robustness, NearFlatAndBoundary) {
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1, 1);
  const TriMesh flat = hex_patch(6, 0.1, [&](double, double) { return 1e-14 * U(rng); }, 0.3, false);
  const TriMesh cap = hex_patch(6, 0.1, [](double x, double y) { return std::sqrt(4 - x * x - y * y); },
                                0.3, false);
  for (int d = 1; d <= 6; ++d) {
    const SurfaceFitter S(flat, {.degree = d});
    expect_finite(flat, S, "flat");
    for (auto v : flat.vertices()) EXPECT_GT(S.normal(v).z(), 1 - 1e-6);
    const SurfaceFitter C(cap, {.degree = d});
    expect_finite(cap, C, "cap");
    double err = 0;  // one-sided boundary fits still approximate the sphere of radius 2
    for (auto v : cap.vertices()) err = std::max(err, (C.normal(v) - cap.point(v) / 2).norm());
    EXPECT_LT(err, d == 1 ? 0.1 : 0.05) << d;
    if (d == 4) report("open spherical cap", d, C.stats());
  }
}

TEST(Robustness, ValenceFortyPoles) {
  const TriMesh mesh = testing::latlong_sphere(40, 40);
  for (int d = 1; d <= 6; ++d) {
    const SurfaceFitter S(mesh, {.degree = d});
    expect_finite(mesh, S, "latlong");
    const VertexHandle north(0);
    EXPECT_EQ(mesh.valence(north), 40u);
    EXPECT_GT(S.normal(north).z(), 1 - 1e-6);
    double eH = 0;
    for (auto v : mesh.vertices()) eH = std::max(eH, std::abs(S.differential(v).H + 1));
    std::printf("  latlong 40x40 d=%d  pole ring %.1f stencil %d degree %d  max|H+1| %.2e\n", d,
                S.fit(north).ring, S.fit(north).stencil_size, S.fit(north).degree_used, eH);
    report("latlong 40x40", d, S.stats());
    if (d >= 2) {
      EXPECT_LT(eH, 0.05);
    }
  }
}

TEST(Robustness, DuplicatePointsAndFolds) {
  TriMesh dup = hex_patch(5, 0.1, [](double x, double y) { return x * x - 0.5 * y * y; }, 0.2, false);
  // vertex 0 (centre) moved onto its first neighbour: two vertices at the same position,
  // zero-area triangles.
  const VertexHandle nb = *dup.vv_range(VertexHandle(0)).begin();
  dup.set_point(VertexHandle(0), dup.point(nb));
  // Fold: z = 3|x| gives normals 143 degrees apart across the crease.
  const TriMesh fold = hex_patch(5, 0.1, [](double x, double) { return 3 * std::abs(x); }, 0.1, false);
  for (int d = 1; d <= 6; ++d) {
    const SurfaceFitter S(dup, {.degree = d});
    expect_finite(dup, S, "duplicate");
    const SurfaceFitter F(fold, {.degree = d});
    expect_finite(fold, F, "fold");
    EXPECT_GT(F.stats().too_coarse, 0);
    if (d == 3) {
      report("duplicate point", d, S.stats());
      report("fold", d, F.stats());
    }
  }
}

TEST(ThreadSafety, ParallelBuildAndQueriesMatchSequential) {
  const TriMesh mesh = testing::ico_sphere(4);
  const SurfaceFitter S1(mesh, {.degree = 3, .threads = 1});
  const SurfaceFitter S3(mesh, {.degree = 3, .threads = 3});
  for (auto v : mesh.vertices()) {
    ASSERT_EQ(S1.fit(v).coeffs, S3.fit(v).coeffs);
    ASSERT_EQ(S1.fit(v).w, S3.fit(v).w);
  }
  const int nv = static_cast<int>(mesh.n_vertices());
  std::vector<Vec3> targets(nv);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.02, 0.02);
  for (int i = 0; i < nv; ++i) targets[i] = mesh.point(VertexHandle(i)) + Vec3(U(rng), U(rng), U(rng));
  std::vector<Vec3> seq(nv), seqg(nv), par(nv), parg(nv);
  std::vector<double> seqH(nv), parH(nv);
  for (int i = 0; i < nv; ++i) {
    seq[i] = S1.project(VertexHandle(i), targets[i]);
    seqg[i] = S1.project_global(targets[i]);
    seqH[i] = S1.differential(VertexHandle(i)).H;
  }
  std::vector<std::thread> pool;
  for (int t = 0; t < 4; ++t)
    pool.emplace_back([&, t] {
      for (int i = t; i < nv; i += 4) {
        par[i] = S3.project(VertexHandle(i), targets[i]);
        parg[i] = S3.project_global(targets[i]);
        parH[i] = S3.differential(VertexHandle(i)).H;
      }
    });
  for (auto& th : pool) th.join();
  EXPECT_EQ(seq, par);
  EXPECT_EQ(seqg, parg);
  EXPECT_EQ(seqH, parH);
}

}  // namespace
}  // namespace remesh::fitting

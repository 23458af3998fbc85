// SurfaceFitter: reproduction, WALF interpolation/C0 (§12.3), locate/project, differential.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include "core/fitting/local_fit.h"
#include "core/fitting/surface_fitter.h"
#include "core/io/mesh_io.h"
#include "tests/fitting/test_meshes.h"

namespace remesh::fitting {
namespace {

using testing::hex_patch;
using testing::ico_sphere;

TEST(SurfaceFitter, RejectsBadDegree) {
  const TriMesh m = ico_sphere(1);
  EXPECT_THROW(SurfaceFitter(m, {.degree = 0}), std::invalid_argument);
  EXPECT_THROW(SurfaceFitter(m, {.degree = 7}), std::invalid_argument);
}

TEST(SurfaceFitter, TiltedPlaneReproducedAllDegrees) {
  const Vec3 n = Vec3(0.3, -0.2, 1).normalized();
  auto plane = [](double x, double y) { return -0.3 * x + 0.2 * y; };  // n . (x,y,z) = 0
  const TriMesh mesh = hex_patch(7, 0.1, plane, 0.25, false);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> U(-0.03, 0.03);
  for (int d = 1; d <= 6; ++d) {
    for (FitMode mode : {FitMode::interpolatory, FitMode::approximating}) {
      const SurfaceFitter S(mesh, {.degree = d, .mode = mode});
      double err = 0, nerr = 0, herr = 0;
      for (auto v : mesh.vertices()) {
        const Vec3 x = mesh.point(v);
        const Vec3 q = S.project(v, x + Vec3(U(rng), U(rng), U(rng)));
        err = std::max(err, std::abs(n.dot(q)));
        nerr = std::max(nerr, (S.normal(v) - n).norm());
        const Differential D = S.differential(v);
        herr = std::max({herr, std::abs(D.H), std::abs(D.K)});
      }
      EXPECT_LT(err, 1e-12) << "d=" << d;
      EXPECT_LT(nerr, 1e-12) << "d=" << d;
      EXPECT_LT(herr, 1e-9) << "d=" << d;
    }
  }
}

// Centrally symmetric jittered patch and an even polynomial: the centre's frame is exactly
// vertical, so the fit at the centre must recover the Taylor coefficients.
TEST(SurfaceFitter, EvenPolynomialCoefficientsAtSymmetricCentre) {
  const double c20 = 0.8, c11 = -0.5, c02 = 1.3, c40 = 2, c31 = -1, c22 = 0.5, c13 = 1.5,
               c04 = -2.5, c60 = 3, c33 = -4, c06 = 5;
  auto poly = [&](int deg) {
    return [=](double x, double y) {
      double z = c20 * x * x / 2 + c11 * x * y + c02 * y * y / 2;
      if (deg >= 4)
        z += c40 * std::pow(x, 4) / 24 + c31 * std::pow(x, 3) * y / 6 + c22 * x * x * y * y / 4 +
             c13 * x * std::pow(y, 3) / 6 + c04 * std::pow(y, 4) / 24;
      if (deg >= 6)
        z += c60 * std::pow(x, 6) / 720 + c33 * std::pow(x * y, 3) / 36 + c06 * std::pow(y, 6) / 720;
      return z;
    };
  };
  std::printf("  deg(P) d  max scaled coefficient error at the centre\n");
  for (int degP : {2, 4, 6}) {
    const double h = 0.1;
    const TriMesh mesh = hex_patch(8, h, poly(degP), 0.2, true, 11);
    for (int d = degP; d <= 6; ++d) {
      const SurfaceFitter S(mesh, {.degree = d});
      const VertexFit& f = S.fit(VertexHandle(0));
      ASSERT_EQ(f.degree_used, d);
      ASSERT_NEAR(f.w.z(), 1, 1e-14);
      // exact coefficients in the factorial basis (frame t1 = x, t2 = y)
      std::vector<double> exact(num_coeffs(d), 0);
      exact[3] = c20, exact[4] = c11, exact[5] = c02;
      if (degP >= 4 && d >= 4) exact[10] = c40, exact[11] = c31, exact[12] = c22, exact[13] = c13, exact[14] = c04;
      if (degP >= 6) exact[21] = c60, exact[24] = c33, exact[27] = c06;
      const double rho = 4 * h;
      double err = 0, fmax = 0.5 * 3 * rho * rho;
      for (int i = 0; i < num_coeffs(d); ++i) {
        const auto [j, k] = monomial_exponents(i);
        err = std::max(err, std::abs(f.coeffs[i] - exact[i]) * std::pow(rho, j + k) / fmax);
      }
      std::printf("  %d      %d  %.2e\n", degP, d, err);
      EXPECT_LT(err, d <= 4 ? 1e-9 : 1e-6) << "P=" << degP << " d=" << d;
      const Differential D = S.differential(VertexHandle(0));
      EXPECT_NEAR(D.K, c20 * c02 - c11 * c11, 1e-6);
      EXPECT_NEAR(D.H, 0.5 * (c20 + c02), 1e-6);
    }
  }
}

TEST(SurfaceFitter, WalfInterpolatesAndIsC0) {
  const TriMesh mesh = ico_sphere(2);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(0, 1);
  for (int d = 1; d <= 6; ++d) {
    const SurfaceFitter S(mesh, {.degree = d});
    double vint = 0, c0 = 0, cedge = 0;
    for (auto f : mesh.faces()) {
      int i = 0;
      for (auto v : mesh.fv_range(f)) {
        Eigen::Vector3d b = Eigen::Vector3d::Zero();
        b[i++] = 1;
        vint = std::max(vint, (S.evaluate(f, b) - mesh.point(v)).norm());
      }
    }
    for (auto e : mesh.edges()) {
      const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
      const VertexHandle a = mesh.from_vertex_handle(h0), b = mesh.to_vertex_handle(h0);
      const double t = U(rng);
      auto on_face = [&](HalfedgeHandle h) {
        const FaceHandle f = mesh.face_handle(h);
        Eigen::Vector3d bary = Eigen::Vector3d::Zero();
        int i = 0;
        for (auto v : mesh.fv_range(f)) {
          if (v == a) bary[i] = 1 - t;
          if (v == b) bary[i] = t;
          ++i;
        }
        return S.evaluate(f, bary);
      };
      const Vec3 p0 = on_face(h0), p1 = on_face(h1), pe = S.evaluate_edge(a, b, t);
      c0 = std::max(c0, (p0 - p1).norm());
      cedge = std::max(cedge, (p0 - pe).norm());
    }
    EXPECT_LT(vint, 1e-15) << d;
    EXPECT_LT(c0, 1e-15) << d;
    EXPECT_LT(cedge, 1e-15) << d;
    for (auto v : mesh.vertices()) EXPECT_LT((S.project(v, mesh.point(v)) - mesh.point(v)).norm(), 1e-14);
  }
}

TEST(SurfaceFitter, LocateRecoversBarycentricsAndProjectsOutsideOneRing) {
  const TriMesh mesh = ico_sphere(3);
  const SurfaceFitter S(mesh, {.degree = 3});
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> U(0, 1);
  double berr = 0, rerr = 0;
  for (auto v : mesh.vertices()) {
    for (auto f : mesh.vf_range(v)) {
      double a = U(rng), b = U(rng);
      if (a + b > 1) a = 1 - a, b = 1 - b;
      const Eigen::Vector3d xi(1 - a - b, a, b);
      Vec3 p = Vec3::Zero();
      int i = 0;
      for (auto w : mesh.fv_range(f)) p += xi[i++] * mesh.point(w);
      const Location loc = S.locate(v, p);
      EXPECT_FALSE(loc.fallback);
      if (loc.face == f) berr = std::max(berr, (loc.bary - xi).norm());
      // points in the 2-ring (outside the one-ring of v) still project onto the sphere
      const Vec3 far = mesh.point(v) + 1.5 * (p - mesh.point(v));
      const Vec3 q = S.project(v, far);
      rerr = std::max(rerr, std::abs(q.norm() - 1));
    }
  }
  EXPECT_LT(berr, 1e-12);
  EXPECT_LT(rerr, 2e-4);
  EXPECT_EQ(S.fallback_count(), 0);
  // locate_global == local result, including points off the surface
  std::normal_distribution<double> N;
  double gerr = 0;
  for (int k = 0; k < 500; ++k) {
    const Vec3 p = Vec3(N(rng), N(rng), N(rng)).normalized() * (1 + 0.02 * N(rng));
    const Vec3 q = S.project_global(p);
    gerr = std::max(gerr, std::abs(q.norm() - 1));
    const Location loc = S.locate_global(p);
    EXPECT_FALSE(loc.fallback);
    const Vec3 lin = S.project_linear(mesh.from_vertex_handle(mesh.halfedge_handle(loc.face)), p);
    EXPECT_LT((lin - p).norm(), 0.1);
  }
  EXPECT_LT(gerr, 2e-4);
  EXPECT_EQ(S.fallback_count(), 0);
  // far away from the mesh: clamped fallback, counted, no NaN
  const Location far = S.locate(VertexHandle(0), Vec3(5, 5, 5));
  EXPECT_TRUE(far.fallback);
  EXPECT_TRUE(far.bary.allFinite());
  EXPECT_EQ(S.fallback_count(), 1);
}

TEST(SurfaceFitter, SphereDifferentialAndFallback) {
  const TriMesh mesh = ico_sphere(3);
  for (int d = 1; d <= 4; ++d) {
    const SurfaceFitter S(mesh, {.degree = d});
    double eH = 0, eK = 0, en = 0;
    for (auto v : mesh.vertices()) {
      const Differential D = S.differential(v);
      const Vec3 n = mesh.point(v).normalized();
      eH = std::max(eH, std::abs(D.H + 1));
      eK = std::max(eK, std::abs(D.K - 1));
      en = std::max(en, (D.normal - n).norm());
      EXPECT_NEAR(D.d1.dot(D.normal), 0, 1e-12);
      EXPECT_LE(D.k2, D.k1);
    }
    std::printf("  icosphere(3) d=%d  |dn| %.2e  |dH| %.2e  |dK| %.2e\n", d, en, eH, eK);
    EXPECT_LT(eH, d == 1 ? 0.25 : 0.05);  // d = 1 uses the gradient-of-normals fallback
    EXPECT_LT(eK, d == 1 ? 0.5 : 0.1);
  }
}

// A global projection is never farther from the point than the nearest input vertex (which
// lies on the reconstruction). On a coarse, curved mesh the first triangle of the nearest
// vertex whose prism holds a point can hold it far up its fitted normals: on the 606-vertex
// decimated bunny of tests/data, points a few hundredths of an edge off the facets were
// projected up to 3 mean edges away before.
TEST(SurfaceFitter, GlobalProjectionOfACoarseMeshIsNoFartherThanTheNearestVertex) {
  const TriMesh mesh = io::read_mesh_file(std::string(REMESH_REAL_DATA) + "/bunny-decimated.obj",
                                          {.repair = true});
  const SurfaceFitter S(mesh, {.degree = 2});
  const double h = S.mean_edge_length();
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0, 1), off(-0.2, 0.2);
  double worst = 0, mean_sum = 0;
  int n = 0;
  for (auto f : mesh.faces()) {
    auto it = mesh.cfv_iter(f);
    const Vec3 a = mesh.point(*it), b = mesh.point(*++it), c = mesh.point(*++it);
    double x = u(rng), y = u(rng);
    if (x + y > 1) x = 1 - x, y = 1 - y;
    const Vec3 nrm = (b - a).cross(c - a).normalized();
    const Vec3 p = a + x * (b - a) + y * (c - a) + off(rng) * h * nrm;
    double to_vertex = 1e300;
    for (auto v : mesh.vertices()) to_vertex = std::min(to_vertex, (mesh.point(v) - p).norm());
    const double d = (S.project_global(p) - p).norm();
    ASSERT_LE(d, to_vertex * (1 + 1e-12) + 1e-15) << "face " << f.idx();
    worst = std::max(worst, d / h);
    mean_sum += d / h;
    ++n;
  }
  std::printf("  %d points: projection distance max %.3f h, mean %.3f h\n", n, worst,
              mean_sum / n);
  EXPECT_GT(n, 900);
}

}  // namespace
}  // namespace remesh::fitting

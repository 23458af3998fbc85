// Walton–Meek G1 quartic patches (docs/ALGORITHMS.md §9.2, §12.9).
#include "core/fitting/walton.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

#include "core/fitting/surface_fitter.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh::fitting {
namespace {

TEST(WaltonCubic, BoundaryTangentsAreOrthogonalToNormals) {
  std::mt19937 rng(7);
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    const Vec3 pa(g(rng), g(rng), g(rng)), pb(g(rng), g(rng), g(rng));
    Vec3 na(g(rng), g(rng), g(rng)), nb(g(rng), g(rng), g(rng));
    na.normalize();
    nb.normalize();
    if (na.dot(nb) < -0.5) nb = -nb;
    const auto b = walton_boundary_cubic(pa, pb, na, nb);
    const double scale = (pb - pa).norm();
    EXPECT_NEAR((b[1] - b[0]).dot(na), 0.0, 1e-12 * scale);
    EXPECT_NEAR((b[3] - b[2]).dot(nb), 0.0, 1e-12 * scale);
    EXPECT_EQ(b[0], pa);
    EXPECT_EQ(b[3], pb);
  }
}

class WaltonSphere : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = shapes::icosphere(2);
    fitter_ = std::make_shared<const fitting::SurfaceFitter>(mesh_, fitting::FitOptions{.degree = 2});
    walton_ = std::make_unique<WaltonSurface>(fitter_);
  }
  TriMesh mesh_;
  std::shared_ptr<const fitting::SurfaceFitter> fitter_;
  std::unique_ptr<WaltonSurface> walton_;
};

TEST_F(WaltonSphere, InterpolatesVerticesAndEdgesAgree) {
  for (FaceHandle f : mesh_.faces()) {
    std::array<VertexHandle, 3> v;
    int i = 0;
    for (VertexHandle vh : mesh_.fv_range(f)) v[i++] = vh;
    for (int k = 0; k < 3; ++k)
      EXPECT_LT((walton_->evaluate(f, Eigen::Vector3d::Unit(k)) - mesh_.point(v[k])).norm(), 1e-14);
    // An interior point close to an edge approaches the boundary cubic (C0).
    const double t = 0.3, eps = 1e-9;
    const Vec3 on_edge = walton_->evaluate_edge(v[0], v[1], t);
    const Vec3 near = walton_->evaluate(f, Eigen::Vector3d(1 - t - eps / 2, t - eps / 2, eps));
    EXPECT_LT((on_edge - near).norm(), 1e-7);
    EXPECT_LT((walton_->evaluate_edge(v[0], v[1], t) - walton_->evaluate_edge(v[1], v[0], 1 - t))
                  .norm(),
              1e-15);
  }
}

TEST_F(WaltonSphere, NormalsContinuousAcrossSharedEdges) {
  int checked = 0;
  double worst = 0;
  for (EdgeHandle e : mesh_.edges()) {
    const HalfedgeHandle h = mesh_.halfedge_handle(e, 0);
    const VertexHandle a = mesh_.from_vertex_handle(h), b = mesh_.to_vertex_handle(h);
    for (double t : {0.1, 0.25, 0.5, 0.7, 0.9}) {
      Vec3 n[2];
      for (int side = 0; side < 2; ++side) {
        const FaceHandle f = mesh_.face_handle(mesh_.halfedge_handle(e, side));
        Eigen::Vector3d l = Eigen::Vector3d::Zero();
        int i = 0;
        for (VertexHandle vh : mesh_.fv_range(f)) {
          if (vh == a) l[i] = 1 - t;
          if (vh == b) l[i] = t;
          ++i;
        }
        const PatchPoint p = walton_->evaluate_derivatives(f, l);
        EXPECT_LT((p.x - walton_->evaluate_edge(a, b, t)).norm(), 1e-13);
        n[side] = p.normal();
      }
      worst = std::max(worst, (n[0] - n[1]).norm());
      ++checked;
    }
  }
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst, 1e-9) << "G1 violated across a shared edge";
}

TEST_F(WaltonSphere, VertexNormalsAreThePatchNormals) {
  for (FaceHandle f : mesh_.faces()) {
    int i = 0;
    for (VertexHandle v : mesh_.fv_range(f)) {
      const PatchPoint p = walton_->evaluate_derivatives(f, Eigen::Vector3d::Unit(i++));
      EXPECT_LT((p.normal() - walton_->vertex_normal(v)).norm(), 1e-9);
    }
  }
}

TEST_F(WaltonSphere, ProjectionIsCloseToTheSphere) {
  // At most second order, but much closer than the flat triangles.
  double worst = 0, worst_flat = 0;
  for (VertexHandle v : mesh_.vertices()) {
    for (VertexHandle w : mesh_.vv_range(v)) {
      const Vec3 mid = 0.5 * (mesh_.point(v) + mesh_.point(w));
      worst = std::max(worst, std::abs(walton_->project(v, mid).norm() - 1));
      worst_flat = std::max(worst_flat, std::abs(mid.norm() - 1));
    }
  }
  EXPECT_LT(worst, 0.2 * worst_flat);
}

}  // namespace
}  // namespace remesh::fitting

namespace remesh::fitting {
namespace {

// Accuracy of the patches themselves on torus marching meshes (g = 0.1, 0.05, 0.025): the
// largest distance to the torus of the patch centroids, (1/2) log2(err_1/err_3). With mesh
// normals (Max's weights, first-order on these irregular meshes) the patches are second-order
// accurate; with degree-2 fitted normals third-order, like a degree-2 WALF.
double centroid_order(WaltonNormals normals) {
  const shapes::Torus torus;
  std::vector<double> err;
  for (int k = 0; k < 3; ++k) {
    const TriMesh m = shapes::marching_mesh(torus, 0.1 / (1 << k));
    const auto fit = std::make_shared<const fitting::SurfaceFitter>(m, fitting::FitOptions{.degree = 2});
    const WaltonSurface w(fit, normals);
    double e = 0;
    for (FaceHandle f : m.faces()) {
      const Vec3 p = w.evaluate(f, Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3));
      e = std::max(e, (torus.closest_point(p) - p).norm());
    }
    err.push_back(e);
  }
  const double order = 0.5 * std::log2(err[0] / err[2]);
  std::printf("Walton %s normals: centroid errors %.3e %.3e %.3e, order %.2f\n",
              normals == WaltonNormals::fitted ? "fitted" : "mesh", err[0], err[1], err[2], order);
  return order;
}

TEST(WaltonTorus, MeshNormalsGiveSecondOrderFittedNormalsThirdOrder) {
  const double mesh = centroid_order(WaltonNormals::mesh);
  const double fitted = centroid_order(WaltonNormals::fitted);
  EXPECT_LT(mesh, 2.4);
  EXPECT_GT(fitted, 2.6);
}

TEST(WaltonNormals, MaxWeightsAreExactOnASphere) {
  const TriMesh m = shapes::icosphere(2);
  const auto n = max_weighted_normals(m);
  for (VertexHandle v : m.vertices()) EXPECT_LT((n[v.idx()] - m.point(v)).norm(), 1e-12);
}

}  // namespace
}  // namespace remesh::fitting

// docs/ALGORITHMS.md §12 item 5 and the alpha rule of §4.6 on planar meshes (no fitting needed).
#include "core/optimize/variational_step.h"

#include <gtest/gtest.h>

#include <functional>
#include <utility>

#include "core/fitting/reconstruction.h"
#include "core/optimize/isometry_energy.h"
#include "core/quality/quality.h"
#include "tests/optimize/planar_meshes.h"

namespace remesh::optimize {
namespace {

/// The plane z = 0 of a planar test mesh: normal +z, points stay where they are put, except
/// with a `shift` (a hostile projection that moves the points of some vertices).
class Plane final : public fitting::Reconstruction {
 public:
  explicit Plane(const TriMesh& mesh, std::function<Vec3(VertexHandle)> shift = {})
      : mesh_(mesh), shift_(std::move(shift)) {}
  fitting::ReconstructionKind kind() const override { return fitting::ReconstructionKind::none; }
  const TriMesh& mesh() const override { return mesh_; }
  Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const override {
    return (1.0 - t) * mesh_.point(a) + t * mesh_.point(b);
  }
  Vec3 face_point(FaceHandle, const Eigen::Vector3d&) const override { return Vec3::Zero(); }
  Vec3 project(VertexHandle v, const Vec3& p) const override {
    return shift_ ? Vec3(p + shift_(v)) : p;
  }
  Vec3 normal(VertexHandle) const override { return Vec3(0, 0, 1); }

 private:
  const TriMesh& mesh_;
  std::function<Vec3(VertexHandle)> shift_;
};

TEST(PrismFoldTest, RootOfTheNormalFlip) {
  const Vec3 x1(0, 0, 0), x2(1, 0, 0), x3(0, 1, 0), z(0, 0, 0);
  // Moving x3 straight down by 2 flips the triangle at s = 0.5.
  EXPECT_NEAR(prism_fold_parameter(x1, x2, x3, z, z, Vec3(0, -2, 0)), 0.5, 1e-12);
  // A move parallel to the opposite edge never folds.
  EXPECT_TRUE(std::isinf(prism_fold_parameter(x1, x2, x3, z, z, Vec3(0.5, 0, 0))));
  // Rigid translation never folds.
  const Vec3 t(0.3, 0.2, 0);
  EXPECT_TRUE(std::isinf(prism_fold_parameter(x1, x2, x3, t, t, t)));
}

TEST(VariationalStep, TangentialStepNeverIncreasesEnergyOnJitteredPlane) {
  for (double jitter : {0.1, 0.25, 0.4}) {
    auto mesh = testing_meshes::jittered_grid(12, jitter);
    const Plane planar(mesh);
    const auto free = free_vertices(mesh, nullptr);
    std::vector<Vec3> boundary;
    for (auto v : mesh.vertices())
      if (!free[v.idx()]) boundary.push_back(mesh.point(v));
    double e = total_energy(mesh);
    const double e0 = e;
    std::printf("jitter %.2f: E0 = %.4f min angle %.2f", jitter, e0,
                quality::min_angle(mesh) * 180 / M_PI);
    for (int it = 0; it < 15; ++it) {
      const auto r = variational_step(mesh, &planar);
      EXPECT_LE(r.energy_after, r.energy_before + 1e-12) << "iteration " << it;
      EXPECT_NEAR(r.energy_before, e, 1e-9);
      e = r.energy_after;
      EXPECT_EQ(quality::count_folded(mesh), 0);
    }
    std::printf(" -> E = %.4f min angle %.2f\n", e, quality::min_angle(mesh) * 180 / M_PI);
    EXPECT_LT(e, e0);
    // Boundary fixed, everything stays in the plane.
    size_t k = 0;
    for (auto v : mesh.vertices()) {
      EXPECT_EQ(mesh.point(v).z(), 0.0);
      if (!free[v.idx()]) {
        EXPECT_EQ(mesh.point(v), boundary[k++]);
      }
    }
  }
}

TEST(VariationalStep, StepsConverge) {
  // Repeated Jacobi steps settle: the displacements shrink by orders of magnitude.
  auto mesh = testing_meshes::jittered_grid(8, 0.2);
  const Plane planar(mesh);
  const double first = variational_step(mesh, &planar).max_displacement;
  for (int it = 0; it < 40; ++it) variational_step(mesh, &planar);
  const auto r = variational_step(mesh, &planar);
  std::printf("max displacement: first step %.3e, step 42 %.3e\n", first, r.max_displacement);
  EXPECT_LT(r.max_displacement, 0.02 * first);
}

TEST(VariationalStep, LengthCapAndFoldTestLimitAlpha) {
  auto mesh = testing_meshes::jittered_grid(4, 0.0);
  std::vector<Vec3> d(mesh.n_vertices(), Vec3::Zero());
  // One interior vertex pushed far across its neighbours.
  const int v = 6;
  d[v] = Vec3(10, 0, 0);
  std::vector<double> alpha;
  const auto r = scale_displacements(mesh, d, alpha);
  EXPECT_LE(alpha[v] * d[v].norm(), 0.5 + 1e-12);  // length cap: half the shortest edge (1)
  EXPECT_FALSE(r.voided);
  for (auto f : mesh.faces()) {
    std::array<int, 3> id{};
    int i = 0;
    for (auto w : mesh.fv_range(f)) id[i++] = w.idx();
    EXPECT_GE(prism_fold_parameter(mesh.point(VertexHandle(id[0])), mesh.point(VertexHandle(id[1])),
                                   mesh.point(VertexHandle(id[2])), alpha[id[0]] * d[id[0]],
                                   alpha[id[1]] * d[id[1]], alpha[id[2]] * d[id[2]]),
              1.0);
  }
}

TEST(VariationalStep, PostCheckBacktracksAProjectionThatFolds) {
  auto mesh = testing_meshes::jittered_grid(6, 0.3);
  // A hostile "projection" that throws vertex 8 far away: the post-check must undo it.
  const Plane hostile(mesh, [](VertexHandle v) { return v.idx() == 8 ? Vec3(5, 5, 0) : Vec3::Zero(); });
  const auto r = variational_step(mesh, &hostile);
  EXPECT_GT(r.backtrack_rounds, 0);
  EXPECT_GT(r.reset, 0);
  EXPECT_EQ(quality::count_folded(mesh), 0);
}

}  // namespace
}  // namespace remesh::optimize

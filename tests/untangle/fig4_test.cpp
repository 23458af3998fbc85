// Paper Fig. 4 / docs/ALGORITHMS.md §10.4: folded ellipsoid (1, 2, 3) marching mesh (g = 0.2),
// perturbed by 0.01 g U(0,1) in random directions and projected back. Untangling removes every
// fold; the optimization then reaches min angle >= 35 deg and max <= 100 deg while the
// vertices stay on the surface within the reconstruction's own error.
// Paper: 47 folds -> 0 after 3 iterations (min angle 18 deg), then 37.6 / 98.1 deg.
#include <gtest/gtest.h>

#include <cmath>

#include "core/fitting/surface_fitter.h"
#include "core/optimize/optimize.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"
#include "core/untangle/untangle.h"

namespace remesh::untangle {
namespace {

double max_dist(const TriMesh& mesh, const shapes::ImplicitSurface& s) {
  double d = 0;
  for (auto v : mesh.vertices())
    d = std::max(d, (mesh.point(v) - s.closest_point(mesh.point(v))).norm());
  return d;
}

// Error of the WALF reconstruction of `mesh` itself: max distance of the WALF points at the
// face centroids and edge midpoints to the exact surface.
double walf_error(const TriMesh& mesh, const shapes::ImplicitSurface& s, int degree) {
  const fitting::SurfaceFitter fitter(mesh, {.degree = degree});
  double e = 0;
  for (auto f : mesh.faces()) {
    for (const Eigen::Vector3d& b : {Eigen::Vector3d(1.0 / 3, 1.0 / 3, 1.0 / 3), Eigen::Vector3d(0.5, 0.5, 0),
                                     Eigen::Vector3d(0, 0.5, 0.5), Eigen::Vector3d(0.5, 0, 0.5)}) {
      const Vec3 q = fitter.evaluate(f, b);
      e = std::max(e, (q - s.closest_point(q)).norm());
    }
  }
  return e;
}

TEST(Fig4, UntangleFoldedEllipsoid) {
  const auto surf = shapes::parse_reference("ellipsoid:a=1,b=2,c=3");
  const double g = 0.2;
  auto mesh = shapes::marching_mesh(*surf, g);
  // Marching-tetrahedra meshes have many slivers, so a perturbation of 1% of the grid spacing
  // already folds tens of triangles (amplitude g folds thousands); seed 4 gives 47 folds, the
  // paper's count.
  shapes::perturb(mesh, *surf, 0.01 * g, 4);
  const auto q0 = quality::quality_report(mesh);
  std::printf("Fig. 4 input: %lld vertices, %lld faces, %lld folded, angles %.2f..%.2f deg\n",
              static_cast<long long>(q0.vertices), static_cast<long long>(q0.faces),
              static_cast<long long>(q0.folded), q0.min_angle_deg, q0.max_angle_deg);
  EXPECT_GE(q0.folded, 10);
  EXPECT_LT(q0.folded, 100);

  UntangleOptions uo;
  uo.fit.degree = 2;
  const auto ur = untangle(mesh, uo, [](int it, const UntangleIterationResult& r) {
    std::printf("  untangle %2d: folded %3lld  min angle %6.2f  flips %lld/%lld\n", it,
                static_cast<long long>(r.folded), r.min_angle_deg,
                static_cast<long long>(r.valence_flips), static_cast<long long>(r.angle_flips));
  });
  EXPECT_TRUE(ur.success);
  EXPECT_EQ(ur.folded_after, 0);
  const double fit_err = walf_error(mesh, *surf, 2);
  std::printf("after untangling (%d iterations): folded %lld, min angle %.2f, dist %.2e, "
              "WALF error %.2e\n",
              ur.iterations, static_cast<long long>(ur.folded_after), ur.min_angle_after_deg,
              max_dist(mesh, *surf), fit_err);

  optimize::OptimizeOptions oo;
  oo.fit.degree = 2;
  quality::QualityReport q;
  for (int it = 1; it <= 60; ++it) {
    const auto r = optimize::optimize_iteration(mesh, oo);
    q = quality::quality_report(mesh);
    if (it % 5 == 0 || !r.accepted)
      std::printf("  optimize %2d: min %6.2f max %6.2f valence %d..%d folded %lld dist %.2e\n", it,
                  q.min_angle_deg, q.max_angle_deg, q.valence_min, q.valence_max,
                  static_cast<long long>(q.folded), max_dist(mesh, *surf));
    if (!r.accepted) break;
  }
  const double dist = max_dist(mesh, *surf);
  std::printf("Fig. 4 result: min %.2f max %.2f deg, folded %lld, max dist to ellipsoid %.2e "
              "(WALF error %.2e); paper 37.6 / 98.1 deg\n",
              q.min_angle_deg, q.max_angle_deg, static_cast<long long>(q.folded), dist, fit_err);
  EXPECT_EQ(q.folded, 0);
  EXPECT_GE(q.min_angle_deg, 35.0);
  EXPECT_LE(q.max_angle_deg, 100.0);
  EXPECT_LE(dist, fit_err);
}

}  // namespace
}  // namespace remesh::untangle

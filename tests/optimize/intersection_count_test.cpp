// The optimization's intersection guard counts the pairs before a move only when the moved
// mesh has one (OptimizeOptions::expect_intersections counts them up front instead, a hint of
// cost). Both ways must give the same iteration, bit for bit, on a mesh whose faces intersect:
// there the pairs before the move are needed, and the lazy count makes them on a hierarchy of
// its own at the old positions.
#include <gtest/gtest.h>

#include <vector>

#include "core/optimize/optimize.h"
#include "core/quality/self_intersection.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh::optimize {
namespace {

/// Two perturbed unit icospheres, the second shifted by `shift` along x: one mesh whose two
/// components cut through each other along a circle.
TriMesh crossing_spheres(double shift) {
  const shapes::Sphere sphere;
  TriMesh a = shapes::icosphere(2);
  shapes::perturb(a, sphere, 0.3, 5);
  TriMesh b = shapes::icosphere(2);
  shapes::perturb(b, sphere, 0.3, 7);
  const int n = static_cast<int>(a.n_vertices());
  for (auto v : b.vertices()) a.add_vertex(b.point(v) + Vec3(shift, 0, 0));
  for (auto f : b.faces()) {
    std::vector<VertexHandle> c;
    for (auto v : b.fv_range(f)) c.emplace_back(v.idx() + n);
    a.add_face(c);
  }
  return a;
}

/// Vertices whose positions differ (bit for bit) between two meshes of the same vertices.
int differing(const TriMesh& a, const TriMesh& b) {
  int n = 0;
  for (auto v : a.vertices()) n += a.point(v) != b.point(v);
  return n;
}

TEST(IntersectionCount, LazyAndUpFrontCountsGiveTheSameIteration) {
  // (Unguarded, this mesh's variational step makes 258 pairs 272.)
  const TriMesh start = crossing_spheres(0.5);
  const int64_t before = quality::count_self_intersections(start);
  ASSERT_GT(before, 0) << "the test needs intersecting faces";
  for (const bool smoothing : {false, true}) {
    TriMesh lazy = start, eager = start;
    OptimizeOptions o;
    o.threads = 1;
    o.valence_flips = o.energy_flips = false;  // the moves alone
    // Below the input's worst angle: the smoothing step; 0: the variational step.
    o.smoothing_below_deg = smoothing ? 180 : 0;
    o.expect_intersections = false;
    optimize_iteration(lazy, o);
    o.expect_intersections = true;
    optimize_iteration(eager, o);
    ASSERT_EQ(lazy.n_faces(), eager.n_faces());
    EXPECT_EQ(differing(lazy, eager), 0) << (smoothing ? "smoothing" : "variational step");
    EXPECT_GT(differing(lazy, start), 0) << "the iteration moved nothing";
    EXPECT_LE(quality::count_self_intersections(lazy), before) << "the guard let a pair in";
  }
}

}  // namespace
}  // namespace remesh::optimize

#include "core/adapt/cover.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "core/adapt/detail/guards.h"
#include "core/fitting/vertex_grid.h"
#include "core/geometry/angles.h"
#include "core/quality/intersection_guard.h"
#include "core/quality/mesh_distance.h"
#include "core/quality/self_intersection.h"

namespace remesh::adapt {
namespace {

/// Output vertices farther than this many radii (two output edges, the radius being half of
/// one) from an input vertex are not tried for it.
constexpr double kReachRadii = 4;

/// Whether moving v to x passes the guards; the mesh is left unchanged.
bool move_allowed(const TriMesh& mesh, VertexHandle v, const Vec3& x, double min_angle_rad,
                  const quality::IntersectionGuard* guard) {
  std::vector<quality::TriangleRef> made;
  std::vector<FaceHandle> replaced;
  for (FaceHandle f : mesh.vf_range(v)) {
    quality::TriangleRef t = quality::face_triangle(mesh, f);
    const Vec3 n_old = (t.points[1] - t.points[0]).cross(t.points[2] - t.points[0]);
    for (int k = 0; k < 3; ++k)
      if (t.vertices[k] == v.idx()) t.points[k] = x;
    const auto& p = t.points;
    if (detail::turns_over((p[1] - p[0]).cross(p[2] - p[0]), n_old)) return false;
    for (const double a : geometry::triangle_angles(p[0], p[1], p[2]))
      if (a < min_angle_rad) return false;
    made.push_back(t);
    replaced.push_back(f);
  }
  const auto folds = quality::fold_change(mesh, replaced, made);
  if (folds.after > folds.before) return false;
  return !guard || !guard->adds_intersections(made, replaced);
}

}  // namespace

CoverResult cover(TriMesh& mesh, const TriMesh& input, const CoverOptions& options) {
  CoverResult r;
  if (!(options.radius > 0) || mesh.n_faces() == 0) return r;
  std::optional<quality::IntersectionGuard> guard;
  std::vector<char> moved(mesh.n_vertices(), 0);  // each output vertex takes one input vertex
  auto movable = [&](VertexHandle v) {
    return !moved[v.idx()] && !mesh.is_boundary(v) && !mesh.is_isolated(v) &&
           !(options.locked && static_cast<size_t>(v.idx()) < options.locked->size() &&
             (*options.locked)[v.idx()]);
  };
  const double min_angle_rad = options.min_angle_deg * M_PI / 180.0;
  const double reach2 = kReachRadii * kReachRadii * options.radius * options.radius;
  const auto candidates = static_cast<size_t>(std::max(options.candidates, 1));
  for (int round = 0;; ++round) {  // the count after a round is the next round's start
    const auto points =
        quality::MeshDistance(mesh, options.radius).uncovered(input, options.max_points);
    if (round == 0) r.uncovered_before = static_cast<int64_t>(points.size());
    r.uncovered_after = static_cast<int64_t>(points.size());
    if (points.empty() || round == options.rounds) break;
    if (!guard && options.guard_intersections) guard.emplace(mesh);
    // The vertices movable at the round's start, in a grid of cells of two radii.
    std::vector<Vec3> at;
    std::vector<int> id;
    for (VertexHandle v : mesh.vertices())
      if (movable(v)) at.push_back(mesh.point(v)), id.push_back(v.idx());
    const fitting::VertexGrid grid(at, 2 * options.radius);
    std::vector<int> near;
    int64_t moved_now = 0;
    for (const Vec3& x : points) {
      // The nearest movable ones within reach, nearest first (those moved this round skipped).
      grid.nearest(x, static_cast<int>(candidates + static_cast<size_t>(moved_now)), near);
      size_t tried = 0;
      for (const int i : near) {
        const VertexHandle v(id[static_cast<size_t>(i)]);
        if (!movable(v)) continue;
        if (tried++ == candidates || (at[static_cast<size_t>(i)] - x).squaredNorm() > reach2) break;
        std::optional<Vec3> to;
        for (const double t : {1.0, 0.75, 0.5}) {
          if (t < 1 && !options.surface) break;
          const Vec3 y =
              t < 1 ? options.surface->project_global((1 - t) * mesh.point(v) + t * x) : x;
          if (move_allowed(mesh, v, y, min_angle_rad, guard ? &*guard : nullptr)) {
            to = y;
            break;
          }
        }
        if (!to) continue;
        mesh.set_point(v, *to);
        moved[v.idx()] = 1;
        ++moved_now;
        if (guard) {
          std::vector<FaceHandle> around(mesh.vf_range(v).begin(), mesh.vf_range(v).end());
          guard->update(around);
        }
        break;
      }
    }
    r.moved += moved_now;
    if (moved_now == 0) break;
  }
  return r;
}

}  // namespace remesh::adapt

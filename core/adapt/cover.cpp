#include "core/adapt/cover.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <unordered_map>
#include <utility>

#include "core/quality/intersection_guard.h"
#include "core/quality/mesh_distance.h"
#include "core/quality/quality.h"
#include "core/quality/self_intersection.h"

namespace remesh::adapt {
namespace {

constexpr int64_t kRings = 2;     ///< cells searched either way of a point's cell
constexpr double kTurnCos = 0.5;  ///< a moved triangle turns by at most 60 deg (as a split's)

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
    const Vec3 n_new = (p[1] - p[0]).cross(p[2] - p[0]);
    const double l = n_new.norm() * n_old.norm();
    if (!(l > 0) || n_new.dot(n_old) < kTurnCos * l) return false;
    for (int k = 0; k < 3; ++k) {
      const Vec3 a = (p[(k + 1) % 3] - p[k]).normalized(), b = (p[(k + 2) % 3] - p[k]).normalized();
      if (std::acos(std::clamp(a.dot(b), -1.0, 1.0)) < min_angle_rad) return false;
    }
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
  // The vertices at their starting positions in cells of two radii (an output edge where the
  // radius is half of one): every vertex within kRings cells of a point is found. A vertex
  // that moved is no longer movable, so the grid stays right for the ones that are.
  const double cell = 2 * options.radius;
  auto cell_of = [&](const Vec3& p) {
    std::array<int64_t, 3> c{};
    for (int k = 0; k < 3; ++k)  // bounded: far-off cells share a key, never overflow
      c[static_cast<size_t>(k)] =
          static_cast<int64_t>(std::clamp(std::floor(p[k] / cell), -0x1p52, 0x1p52));
    return c;
  };
  auto key = [](const std::array<int64_t, 3>& c) {
    return (static_cast<uint64_t>(c[0]) * 73856093u) ^ (static_cast<uint64_t>(c[1]) * 19349663u) ^
           (static_cast<uint64_t>(c[2]) * 83492791u);
  };
  std::unordered_map<uint64_t, std::vector<int>> grid;
  for (int round = 0;; ++round) {  // the count after a round is the next round's start
    const auto points =
        quality::MeshDistance(mesh, options.radius).uncovered(input, options.max_points);
    if (round == 0) r.uncovered_before = static_cast<int64_t>(points.size());
    r.uncovered_after = static_cast<int64_t>(points.size());
    if (points.empty() || round == options.rounds) break;
    if (!guard && options.guard_intersections) guard.emplace(mesh);
    if (grid.empty())
      for (VertexHandle v : mesh.vertices())
        if (movable(v) && std::isfinite(mesh.point(v).squaredNorm()))
          grid[key(cell_of(mesh.point(v)))].push_back(v.idx());
    int64_t moved_now = 0;
    for (const Vec3& x : points) {
      // The nearest movable vertices within kRings cells, nearest first.
      std::vector<std::pair<double, int>> near;
      const auto c = cell_of(x);
      for (int64_t i = -kRings; i <= kRings; ++i)
        for (int64_t j = -kRings; j <= kRings; ++j)
          for (int64_t l = -kRings; l <= kRings; ++l) {
            const auto it = grid.find(key({c[0] + i, c[1] + j, c[2] + l}));
            if (it == grid.end()) continue;
            for (const int vi : it->second) {
              const VertexHandle v(vi);
              if (movable(v)) near.emplace_back((mesh.point(v) - x).squaredNorm(), vi);
            }
          }
      const auto k =
          std::min<size_t>(near.size(), static_cast<size_t>(std::max(options.candidates, 1)));
      std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end());
      for (size_t i = 0; i < k; ++i) {
        const VertexHandle v(near[i].second);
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

#include "core/optimize/optimize.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>
#include <vector>

#include "core/features/features.h"
#include "core/quality/quality.h"
#include "core/quality/self_intersection.h"
#include "core/optimize/smoothing.h"
#include "core/util/parallel.h"

namespace remesh::optimize {
namespace {
constexpr double kRadToDeg = 180.0 / M_PI;

/// After the variational step: the vertices of every triangle it folded (quality::folded_faces;
/// triangles folded before may move) go back to `old`, and so does the neighbourhood of a
/// folded triangle whose own vertices did not move; repeated until no new fold is left (resets
/// only restore old positions, so this terminates). The α rule bounds each vertex's move but
/// does not see folds against the neighbourhood: pipeline_fuzz found a coarse 30-vertex
/// ellipsoid (valence-14 poles) that one step folded. @return vertices put back.
int64_t put_back_new_folds(TriMesh& mesh, const std::vector<Vec3>& old, int threads) {
  // Fold flags at the old positions, computed in place (no copy of the mesh).
  std::vector<Vec3> moved(mesh.n_vertices());
  for (auto v : mesh.vertices()) moved[v.idx()] = mesh.point(v), mesh.set_point(v, old[v.idx()]);
  const auto folded_before = quality::folded_faces(mesh, threads);
  for (auto v : mesh.vertices()) mesh.set_point(v, moved[v.idx()]);
  int64_t resets = 0;
  auto reset = [&](VertexHandle v) {
    if (mesh.point(v) == old[v.idx()]) return false;
    mesh.set_point(v, old[v.idx()]);
    ++resets;
    return true;
  };
  for (bool changed = true; changed;) {
    changed = false;
    const auto folded_after = quality::folded_faces(mesh, threads);
    for (auto f : mesh.faces()) {
      if (!folded_after[f.idx()] || folded_before[f.idx()]) continue;
      bool moved = false;
      for (auto v : mesh.fv_range(f)) moved |= reset(v);
      if (!moved)
        for (auto v : mesh.fv_range(f))
          for (auto w : mesh.vv_range(v)) moved |= reset(w);
      changed |= moved;
    }
  }
  return resets;
}

/// Smallest interior angle of every face at the positions `at`, in degrees (the mesh is put
/// back as it was).
std::vector<double> face_min_angles_deg_at(TriMesh& mesh, const std::vector<Vec3>& at) {
  std::vector<Vec3> now(mesh.n_vertices());
  for (auto v : mesh.vertices()) now[v.idx()] = mesh.point(v), mesh.set_point(v, at[v.idx()]);
  std::vector<double> r(mesh.n_faces());
  parallel_for(static_cast<int64_t>(mesh.n_faces()), 0, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) {
      const FaceHandle f(static_cast<int>(i));
      if (!mesh.status(f).deleted()) r[static_cast<size_t>(i)] = quality::face_min_angle(mesh, f) * kRadToDeg;
    }
  });
  for (auto v : mesh.vertices()) mesh.set_point(v, now[v.idx()]);
  return r;
}

/// After vertices moved from `old` [ours]: every triangle whose smallest angle fell below both
/// its own smallest angle at the old positions (`before`, degrees) and `below_deg` has its
/// moved vertices put back (repeated until none is left; resets only restore old positions,
/// so this terminates): a step may not make a triangle's worst angle worse where it is under
/// `below_deg`. @return vertices put back.
int64_t put_back_worse_angles(TriMesh& mesh, const std::vector<Vec3>& old,
                              const std::vector<double>& before, double below_deg) {
  int64_t resets = 0;
  std::vector<FaceHandle> todo(mesh.faces_begin(), mesh.faces_end());
  while (!todo.empty()) {
    std::vector<FaceHandle> next;
    for (auto f : todo) {
      const double a = quality::face_min_angle(mesh, f) * kRadToDeg;
      if (!(a < below_deg && a < before[f.idx()])) continue;
      for (auto v : mesh.fv_range(f)) {
        if (mesh.point(v) == old[v.idx()]) continue;
        mesh.set_point(v, old[v.idx()]);
        ++resets;
        for (auto g : mesh.vf_range(v)) next.push_back(g);
      }
    }
    std::sort(next.begin(), next.end());
    next.erase(std::unique(next.begin(), next.end()), next.end());
    todo = std::move(next);
  }
  return resets;
}

/// Face pairs of the mesh that intersect (self_intersection.h), as face-index pairs, at the
/// mesh's current positions: `index` (built on this connectivity) is refitted to them, and
/// tests again only the faces of the vertices that moved since its previous count.
std::vector<std::pair<int, int>> intersecting(const TriMesh& mesh, quality::SelfIntersectionIndex& index) {
  std::vector<std::pair<int, int>> r;
  for (const auto& [f, g] : index.refit_pairs(mesh)) r.emplace_back(f.idx(), g.idx());
  return r;
}

using Pairs = std::vector<std::pair<int, int>>;

/// The face pairs that intersect at positions `at` (the mesh's connectivity as it is), counted
/// when first asked for [ours]: a move that leaves no intersecting pair adds none, whatever
/// intersected before, so on a mesh without intersections (most) the count before a move is
/// never needed. Measured on the 100k lat-long sphere: one full count of its 200k faces less an
/// optimization iteration, with the same pairs wherever a count is made.
class PairsAt {
 public:
  explicit PairsAt(Pairs known) : pairs_(std::move(known)), known_(true) {}
  explicit PairsAt(const std::vector<Vec3>& at) : at_(&at) {}
  const Pairs& get(TriMesh& mesh) {
    if (known_) return pairs_;
    // On a hierarchy of its own, so the caller's stays fitted to the current positions, which
    // come back exactly.
    std::vector<Vec3> now(mesh.n_vertices());
    for (auto v : mesh.vertices()) now[v.idx()] = mesh.point(v), mesh.set_point(v, (*at_)[v.idx()]);
    quality::SelfIntersectionIndex index(mesh);
    pairs_ = intersecting(mesh, index);
    for (auto v : mesh.vertices()) mesh.set_point(v, now[v.idx()]);
    known_ = true;
    return pairs_;
  }

 private:
  const std::vector<Vec3>* at_ = nullptr;
  Pairs pairs_;
  bool known_ = false;
};

/// After vertices moved from `old` [ours]: while more face pairs intersect than at the old
/// positions (`before`), the moved vertices of every intersecting pair with a face that
/// intersected nothing before go back half way (all the way after four halvings), and then,
/// if no pair has such a face, those of every pair that is new; repeated (the moves only
/// shrink towards the old positions, so this terminates). So a move never
/// adds an intersection to a mesh that has none, and never raises the count of one that has:
/// where the input itself intersects (suzanne's eyes in its head, a teapot's spout through
/// its body) the intersection curve may move with the vertices; holding every vertex there
/// left poor triangles (suzanne 13.8 -> 5.2 deg). @return the pairs at the final positions.
Pairs put_back_new_intersections(TriMesh& mesh, const std::vector<Vec3>& old, PairsAt& before,
                                 quality::SelfIntersectionIndex& index) {
  std::vector<char> involved;
  std::vector<int> halvings(mesh.n_vertices(), 0);
  for (bool pairwise = false;;) {
    auto now = intersecting(mesh, index);
    if (now.empty()) return now;
    const Pairs& was = before.get(mesh);
    if (now.size() <= was.size()) return now;
    if (involved.empty()) {
      involved.assign(mesh.n_faces(), 0);
      for (const auto& [f, g] : was) involved[static_cast<size_t>(f)] = involved[static_cast<size_t>(g)] = 1;
    }
    bool changed = false;
    for (const auto& pair : now) {
      if (pairwise ? std::binary_search(was.begin(), was.end(), pair)
                   : involved[static_cast<size_t>(pair.first)] && involved[static_cast<size_t>(pair.second)])
        continue;
      for (const int fi : {pair.first, pair.second})
        for (auto v : mesh.fv_range(FaceHandle(fi)))
          if (mesh.point(v) != old[v.idx()]) {
            // Back half way, and all the way once the move is small (a vertex held at its old
            // place among moved neighbours makes poor triangles).
            const Vec3 half = 0.5 * (mesh.point(v) + old[v.idx()]);
            mesh.set_point(v, ++halvings[v.idx()] > 4 ? old[v.idx()] : half);
            changed = true;
          }
    }
    if (!changed) {
      if (pairwise) return now;  // (cannot happen: all reset is the old state)
      pairwise = true;
    }
  }
}

}  // namespace

OptimizeIterationResult optimize_iteration(TriMesh& mesh, const OptimizeOptions& options) {
  OptimizeIterationResult r;
  if (options.valence_flips)
    r.valence_flips = ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::valence,
                                            .policy = options.flip_policy,
                                            .guard_intersections = options.guard_intersections})
                          .flips;
  const double amin = quality::min_angle(mesh) * kRadToDeg;
  r.min_angle_before_deg = amin;

  std::vector<Vec3> old(mesh.n_vertices());
  for (auto v : mesh.vertices()) old[v.idx()] = mesh.point(v);
  // Pairs that intersect before the moves: a move may not add one [ours]. The moves keep the
  // connectivity, so one hierarchy over the faces serves every count until the energy flips.
  std::optional<quality::SelfIntersectionIndex> index;
  if (options.guard_intersections) index.emplace(mesh);
  PairsAt intersecting_before = index && options.expect_intersections
                                    ? PairsAt(intersecting(mesh, *index))
                                    : PairsAt(old);
  PairsAt intersecting_now = intersecting_before;  // at the current positions (when guarded)
  // Feature vertices do not take the surface step: they slide along their curves below.
  const bool features = features::count_feature_edges(mesh) > 0;
  std::vector<char> locked = features::locked_vertices(mesh);
  std::optional<features::FeatureCurves> own_curves;
  const features::FeatureCurves* curves = options.curves;
  StepOptions step_options = options.step;
  if (!locked.empty()) {  // and the caller's own locks
    if (options.step.locked)
      for (size_t i = 0; i < std::min(locked.size(), options.step.locked->size()); ++i)
        locked[i] = locked[i] || (*options.step.locked)[i];
    step_options.locked = &locked;
  }
  if (features && !curves) curves = &own_curves.emplace(mesh, options.fit.degree);
  {
    const auto surface =
        fitting::reconstruct(options.reconstruction, mesh, options.fit, options.threads);
    if (amin < options.smoothing_below_deg) {
      r.smoothed = true;
      const auto s = smoothing_step(mesh, surface.get(), options.threads, step_options.locked,
                                    /*guard_folds=*/true);
      r.max_displacement = s.max_displacement;
      if (options.guard_intersections)
        intersecting_now = PairsAt(put_back_new_intersections(mesh, old, intersecting_before, *index));
    } else {
      auto step = step_options;
      step.threads = options.threads;
      r.step = variational_step(mesh, surface.get(), step);
      r.max_displacement = r.step.max_displacement;
      put_back_new_folds(mesh, old, options.threads);
      // The intersection guard's half-way moves can make a triangle worse again: the two
      // alternate (a few rounds), and the intersection guard has the last word.
      const bool guard_angles = options.guard_angles_below_deg > 0;
      const auto angles_before = guard_angles ? face_min_angles_deg_at(mesh, old) : std::vector<double>{};
      for (int round = 0; round < 4; ++round) {
        const bool reset =
            guard_angles &&
            put_back_worse_angles(mesh, old, angles_before, options.guard_angles_below_deg) > 0;
        if (options.guard_intersections && (round == 0 || reset))
          intersecting_now = PairsAt(put_back_new_intersections(mesh, old, intersecting_before, *index));
        if (!reset) break;
      }
    }
    r.fallbacks = surface->fallback_count();
  }
  r.min_angle_after_deg = quality::min_angle(mesh) * kRadToDeg;
  // Acceptance (§4.8).
  if (!r.smoothed && amin >= options.strict_accept_deg && !(r.min_angle_after_deg > amin)) {
    for (auto v : mesh.vertices()) mesh.set_point(v, old[v.idx()]);
    r.accepted = false;
    r.min_angle_after_deg = amin;
    r.max_displacement = 0;
    intersecting_now = intersecting_before;
  }
  if (curves) {
    std::vector<Vec3> before_slide(mesh.n_vertices());
    for (auto v : mesh.vertices()) before_slide[v.idx()] = mesh.point(v);
    const auto slid = features::slide_features(mesh, *curves, quality::mean_edge_length(mesh));
    // Slides are guarded as the surface step is: no new fold, no new intersection [ours].
    put_back_new_folds(mesh, before_slide, options.threads);
    if (options.guard_intersections && slid.moved > 0)
      put_back_new_intersections(mesh, before_slide, intersecting_now, *index);
    r.feature_moves = slid.moved;
    r.max_displacement = std::max(r.max_displacement, slid.max_displacement);
    r.min_angle_after_deg = quality::min_angle(mesh) * kRadToDeg;
  }
  if (options.energy_flips)
    r.energy_flips = ops::flip_pass(mesh, {.criterion = ops::FlipCriterion::energy,
                                           .policy = options.flip_policy,
                                           .guard_intersections = options.guard_intersections})
                         .flips;
  return r;
}

}  // namespace remesh::optimize

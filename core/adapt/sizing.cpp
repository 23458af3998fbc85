#include "core/adapt/sizing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/features/features.h"
#include "core/util/errors.h"

namespace remesh::adapt {

namespace {
/// C_p of the curved elements' error C_p k^p h^(p+1) (p = 2, 3), measured through the pipeline
/// (--tolerance 1e-3 --refine quadratic|cubic, extra nodes on the input's reconstruction) on
/// the ellipsoid 0.3 : 0.63 : 0.99, whose curvature varies: the elements end at 1.05 and 0.89
/// eps. Not monotone at this coarseness (0.012 / 0.006: 1.03 / 1.22 eps): a few hundred
/// elements, whose worst one depends on more than the local curvature.
constexpr double kCurved[2] = {0.009, 0.005};
}  // namespace

SizingField::SizingField(const fitting::SurfaceFitter& reference, const SizingOptions& o)
    : ref_(&reference) {
  if (!(std::isfinite(o.tolerance) && o.tolerance > 0))
    throw InvalidInput("tolerance: must be a finite distance > 0");
  if (o.order < 1 || o.order > 3) throw InvalidInput("sizing: element order must be 1, 2 or 3");
  if (!(o.gradation > 1) || !std::isfinite(o.gradation))
    throw InvalidInput("gradation: must be > 1");
  const TriMesh& m = reference.mesh();
  Eigen::AlignedBox3d box;
  for (VertexHandle v : m.vertices()) box.extend(m.point(v));
  const double diag = box.isEmpty() ? 1.0 : box.diagonal().norm();
  const double lo = o.min_edge > 0 ? o.min_edge : 1e-3 * diag;
  const double hi = o.max_edge > 0 ? o.max_edge : 0.2 * diag;
  if (!(lo <= hi))
    throw InvalidInput("min_edge / max_edge: min_edge " + std::to_string(lo) +
                       " exceeds max_edge " + std::to_string(hi));
  h_.assign(m.n_vertices(), hi);
  for (VertexHandle v : m.vertices()) {
    if (m.is_isolated(v)) continue;
    const auto d = reference.differential(v);
    const double k = std::max(std::abs(d.k1), std::abs(d.k2));
    double h = hi;
    if (k > 0 && std::isfinite(k))
      h = o.order <= 1 ? std::sqrt(6 * o.tolerance / k) / 1.4
                       : std::pow(o.tolerance / (kCurved[o.order == 2 ? 0 : 1] * std::pow(k, o.order)),
                                  1.0 / (o.order + 1)) / 1.4;
    h_[static_cast<size_t>(v.idx())] = std::clamp(h, lo, hi);
  }
  lo_ = lo;
  gradation_ = o.gradation;
  grade_and_summarize();
}

void SizingField::grade_and_summarize() {
  const TriMesh& m = ref_->mesh();
  // Gradation: h_a <= h_b + (gradation - 1) |ab|, swept until nothing changes.
  const double g = gradation_ - 1;
  for (int sweep = 0; sweep < 100; ++sweep) {
    bool changed = false;
    for (EdgeHandle e : m.edges()) {
      const HalfedgeHandle he = m.halfedge_handle(e, 0);
      const auto a = static_cast<size_t>(m.from_vertex_handle(he).idx());
      const auto b = static_cast<size_t>(m.to_vertex_handle(he).idx());
      const double len = m.calc_edge_length(e);
      if (h_[a] > h_[b] + g * len) h_[a] = h_[b] + g * len, changed = true;
      if (h_[b] > h_[a] + g * len) h_[b] = h_[a] + g * len, changed = true;
    }
    if (!changed) break;
  }
  if (!h_.empty()) {
    const auto [lo, hi] = std::minmax_element(h_.begin(), h_.end());
    h_min_ = *lo;
    h_max_ = *hi;
  }
  predicted_ = 0;
  for (FaceHandle f : m.faces()) {
    double inv = 0;
    Vec3 x[3];
    int k = 0;
    for (VertexHandle v : m.fv_range(f)) {
      const double h = h_[static_cast<size_t>(v.idx())];
      inv += 1 / (h * h);
      x[k++] = m.point(v);
    }
    const double area = 0.5 * (x[1] - x[0]).cross(x[2] - x[0]).norm();
    predicted_ += area * inv / 3 * 2 / std::sqrt(3.0);
  }
}

void SizingField::shrink(const std::vector<Shrink>& regions) {
  const TriMesh& m = ref_->mesh();
  std::vector<double> factor(h_.size(), 1.0);
  std::vector<int> seen(h_.size(), -1);
  std::vector<VertexHandle> stack;
  for (int r = 0; r < static_cast<int>(regions.size()); ++r) {
    const Shrink& s = regions[static_cast<size_t>(r)];
    const auto loc = ref_->locate_global(s.centre);
    if (!loc.face.is_valid() || !(s.factor > 0)) continue;
    stack.clear();
    for (VertexHandle v : m.fv_range(loc.face)) stack.push_back(v);
    while (!stack.empty()) {
      const VertexHandle v = stack.back();
      stack.pop_back();
      const auto i = static_cast<size_t>(v.idx());
      if (seen[i] == r) continue;
      seen[i] = r;
      factor[i] = std::min(factor[i], s.factor);
      for (VertexHandle w : m.vv_range(v))
        if (seen[static_cast<size_t>(w.idx())] != r && (m.point(w) - s.centre).norm() <= s.radius)
          stack.push_back(w);
    }
  }
  for (size_t i = 0; i < h_.size(); ++i)
    if (factor[i] < 1) h_[i] = std::max(lo_, h_[i] * factor[i]);
  grade_and_summarize();
}

double SizingField::operator()(const Vec3& p) const {
  const auto loc = ref_->locate_global(p);
  if (!loc.face.is_valid()) return h_max_;
  double h = 0;
  int i = 0;
  for (VertexHandle v : ref_->mesh().fv_range(loc.face)) h += loc.bary[i++] * h_[static_cast<size_t>(v.idx())];
  return h;
}

ShortFeatureSizing::ShortFeatureSizing(const TriMesh& mesh, double h, double short_len,
                                       double gradation)
    : h_(h), gradation_(gradation), cell_(h / gradation) {
  for (EdgeHandle e : mesh.edges()) {
    if (!features::is_feature(mesh, e) || mesh.is_boundary(e)) continue;
    const HalfedgeHandle he = mesh.halfedge_handle(e, 0);
    const VertexHandle a = mesh.from_vertex_handle(he), b = mesh.to_vertex_handle(he);
    const double len = mesh.calc_edge_length(e);
    if (!(len < short_len) || !features::stays_on_curve(mesh, a, false) ||
        !features::stays_on_curve(mesh, b, false))
      continue;
    const Vec3 mid = 0.5 * (mesh.point(a) + mesh.point(b));
    grid_[key(mid)].push_back(static_cast<int>(edges_.size()));
    edges_.push_back({mid, len});
  }
}

int64_t ShortFeatureSizing::key(const Vec3& p, int dx, int dy, int dz) const {
  // 21 bits a coordinate: cells wrap around beyond +-2^20 (a query then sees extra edges,
  // never misses one within reach).
  auto c = [&](double x, int d) {
    return (static_cast<int64_t>(std::floor(x / cell_)) + d) & ((int64_t{1} << 21) - 1);
  };
  return (c(p.x(), dx) << 42) | (c(p.y(), dy) << 21) | c(p.z(), dz);
}

double ShortFeatureSizing::operator()(const Vec3& p) const {
  double s = h_;
  // An edge lowers the size below h only within h / gradation (one cell) of its midpoint: the
  // 27 cells around p hold every edge that can.
  for (int dx = -1; dx <= 1; ++dx)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dz = -1; dz <= 1; ++dz) {
        const auto it = grid_.find(key(p, dx, dy, dz));
        if (it == grid_.end()) continue;
        for (const int i : it->second) {
          const Edge& e = edges_[static_cast<size_t>(i)];
          s = std::min(s, e.len + gradation_ * (p - e.mid).norm());
        }
      }
  return s;
}

}  // namespace remesh::adapt

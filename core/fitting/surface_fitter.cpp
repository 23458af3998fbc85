#include "core/fitting/surface_fitter.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <string>

#include "core/features/features.h"
#include "core/fitting/curvature.h"
#include "core/fitting/local_fit.h"
#include "core/util/parallel.h"
#include "core/fitting/stencil.h"
#include "core/fitting/vertex_grid.h"
#include "core/geometry/frame.h"
#include "core/geometry/vertex_normals.h"
#include "core/util/errors.h"

namespace remesh::fitting {

namespace {

constexpr double kTau = 1e-6;  // §2.3 classification tolerance

using geometry::Frame;

// Per-thread scratch for building fits.
struct BuildContext {
  explicit BuildContext(const MeshAdjacency& adj) : stencil_builder(adj) { stencil.reserve(256); }
  StencilBuilder stencil_builder;
  std::vector<int> stencil;
  LocalFit solver;
  double u[kMaxRows], v[kMaxRows], f[kMaxRows], w[kMaxRows], g[kMaxRows];
  double coeffs[kMaxCoeffs];
};

// Initial stencils (after the minpts enlargement) of pass 1, reused by the refinement passes
// (stencils are topological). Stored per chunk of the parallel loop.
constexpr int kChunk = 256;
struct StencilCache {
  bool valid = false;
  std::vector<std::vector<int>> data, offset;  // per chunk
  std::vector<double> ring;                    // per vertex
};

struct Candidate {
  int degree = -1;
  double ring = 0;
  int size = 0;
  bool too_coarse = false;
  double coeffs[kMaxCoeffs];
};

}  // namespace

Vec3 VertexFit::eval(const Vec3& p) const {
  const Vec3 d = p - origin;
  const double u = d.dot(t1), v = d.dot(t2);
  const double f = coeffs.empty() ? 0.0 : eval_height(coeffs.data(), degree_used, u, v);
  return origin + u * t1 + v * t2 + f * w;
}

struct SurfaceFitter::Impl {
  TriMesh mesh;
  FitOptions opt;
  MeshAdjacency adj;
  std::vector<Vec3> pts;
  std::vector<VertexFit> fits;
  FitStats stats;
  double mean_edge = 0;
  mutable std::atomic<int64_t> fallbacks{0};
  mutable std::once_flag grid_once;
  mutable std::unique_ptr<VertexGrid> grid;
  size_t source_vertices = 0;
  std::vector<int> next_copy;  ///< cut mesh: the next copy of the same input vertex (a ring)

  void build();
  void fit_all(const std::vector<Vec3>& normals, std::vector<std::unique_ptr<BuildContext>>& ctx,
               StencilCache& cache);
  void fit_vertex(int v, const std::vector<Vec3>& normals, BuildContext& c, StencilCache& cache);
  int fit_stencil(int v, const Frame& fr, const std::vector<Vec3>& normals, BuildContext& c,
                  Candidate& out) const;
  Vec3 fitted_normal(int v) const;
  HeightDerivatives gradient_fallback(int v) const;
  bool newton(int f, const Vec3& p, double xi[3], double& s) const;
  Location locate_impl(int near, const Vec3& p) const;
  /// locate_impl from `near` and from the other copies of its input vertex (cut mesh).
  Location locate_copies(int near, const Vec3& p) const;
  Vec3 blend(const Location& loc) const;
  int threads() const { return resolve_threads(opt.threads); }
};

void SurfaceFitter::Impl::build() {
  if (opt.degree < 1 || opt.degree > kMaxDegree)
    throw InvalidInput("FitOptions.degree = " + std::to_string(opt.degree) +
                       " is outside 1..6");
  for (auto v : mesh.all_vertices())
    if (mesh.status(v).deleted())
      throw InvalidInput("SurfaceFitter: mesh has deleted vertices (vertex " +
                         std::to_string(v.idx()) + "); call garbage_collection() first");
  for (auto f : mesh.all_faces())
    if (mesh.status(f).deleted())
      throw InvalidInput("SurfaceFitter: mesh has deleted faces (face " +
                         std::to_string(f.idx()) + "); call garbage_collection() first");
  adj = MeshAdjacency::build(mesh);
  const int nv = adj.num_vertices();
  pts.resize(nv);
  for (int i = 0; i < nv; ++i) pts[i] = mesh.point(VertexHandle(i));
  double esum = 0;
  for (int i = 0; i < nv; ++i)
    for (int k = adj.vv_offset[i]; k < adj.vv_offset[i + 1]; ++k) esum += (pts[adj.vv[k]] - pts[i]).norm();
  mean_edge = adj.vv.empty() ? 0.0 : esum / static_cast<double>(adj.vv.size());

  // §1.1 area-weighted normals (twice-area weights), guarded against degenerate fans.
  std::vector<Vec3> normals = geometry::area_weighted_normals(mesh);

  fits.assign(nv, VertexFit{});
  std::vector<std::unique_ptr<BuildContext>> ctx(threads());
  StencilCache cache;
  const int nchunks = (nv + kChunk - 1) / kChunk;
  cache.data.resize(nchunks);
  cache.offset.resize(nchunks);
  cache.ring.resize(nv);
  fit_all(normals, ctx, cache);
  cache.valid = true;
  for (int r = 0; r < opt.normal_refinements; ++r) {
    for (int i = 0; i < nv; ++i) normals[i] = fitted_normal(i);
    fit_all(normals, ctx, cache);
  }
  stats.vertices = nv;
  stats.min_degree_used = nv > 0 ? kMaxDegree : 0;
  for (const auto& f : fits) {
    if (f.degree_used < opt.degree) ++stats.degree_reduced;
    if (f.too_coarse) ++stats.too_coarse;
    stats.min_degree_used = std::min(stats.min_degree_used, f.degree_used);
  }
}

void SurfaceFitter::Impl::fit_all(const std::vector<Vec3>& normals,
                                  std::vector<std::unique_ptr<BuildContext>>& ctx,
                                  StencilCache& cache) {
  parallel_chunks(adj.num_vertices(), static_cast<int>(ctx.size()), kChunk,
               [&](int begin, int end, int tid) {
                 if (!ctx[tid]) ctx[tid] = std::make_unique<BuildContext>(adj);
                 if (!cache.valid) {
                   auto& off = cache.offset[begin / kChunk];
                   off.clear();
                   off.push_back(0);
                 }
                 for (int v = begin; v < end; ++v) fit_vertex(v, normals, *ctx[tid], cache);
               });
}

int SurfaceFitter::Impl::fit_stencil(int v, const Frame& fr, const std::vector<Vec3>& normals,
                                     BuildContext& c, Candidate& out) const {
  const Vec3& x = pts[v];
  const bool interp = opt.mode == FitMode::interpolatory;
  int m = 0;
  bool dropped = false;
  for (int j : c.stencil) {
    const double gamma = normals[j].dot(fr.w);
    if (!(gamma > 0)) {
      dropped = true;
      continue;
    }
    const Vec3 d = pts[j] - x;
    c.u[m] = d.dot(fr.t1);
    c.v[m] = d.dot(fr.t2);
    c.f[m] = d.dot(fr.w);
    c.g[m] = gamma;
    ++m;
  }
  compute_weights(c.u, c.v, c.g, m, opt.degree, c.w);
  if (!interp) {  // centre row, §1.6 weight at distance 0
    c.u[m] = c.v[m] = c.f[m] = 0;
    c.w[m] = 1.0 / std::pow(1e-2, 0.5 * opt.degree);
    ++m;
  }
  c.solver.factor(c.u, c.v, c.w, m, opt.degree, interp);
  out.degree = c.solver.solve(c.f, opt.safeguard, out.coeffs);
  out.size = static_cast<int>(c.stencil.size());
  out.too_coarse = dropped;
  return out.degree;
}

void SurfaceFitter::Impl::fit_vertex(int v, const std::vector<Vec3>& normals, BuildContext& c,
                                     StencilCache& cache) {
  const int d = opt.degree;
  const Frame fr = geometry::tangent_frame(normals[v]);  // §1.2
  const double r0 = default_ring(d, opt.noisy);
  double ring = r0;
  const int chunk = v / kChunk, local = v - chunk * kChunk;
  if (cache.valid) {
    const auto& off = cache.offset[chunk];
    const int* data = cache.data[chunk].data();
    c.stencil.assign(data + off[local], data + off[local + 1]);
    ring = cache.ring[v];
  } else {
    c.stencil_builder.build(v, ring, c.stencil, kMaxStencil);
    // Enlarge while under-determined; stop when the component is exhausted.
    size_t prev = c.stencil.size(), prev2 = 0;
    while (static_cast<int>(c.stencil.size()) < min_points(d) && ring < 64) {
      ring += 0.5;
      c.stencil_builder.build(v, ring, c.stencil, kMaxStencil);
      if (c.stencil.size() == prev && prev == prev2) break;
      prev2 = prev;
      prev = c.stencil.size();
    }
    auto& dat = cache.data[chunk];
    dat.insert(dat.end(), c.stencil.begin(), c.stencil.end());
    cache.offset[chunk].push_back(static_cast<int>(dat.size()));
    cache.ring[v] = ring;
  }
  Candidate best, cur;
  const double ring_cap = 2 * r0;
  for (;;) {
    fit_stencil(v, fr, normals, c, cur);
    cur.ring = ring;
    if (cur.degree > best.degree) best = cur;
    if (best.degree >= d || ring >= ring_cap || c.stencil.size() >= kMaxStencil) break;
    ring += 0.5;  // §1.3 regrow rule after a degree reduction
    c.stencil_builder.build(v, ring, c.stencil, kMaxStencil);
  }
  VertexFit& out = fits[v];
  out.origin = pts[v];
  out.t1 = fr.t1;
  out.t2 = fr.t2;
  out.w = fr.w;
  out.degree_used = best.degree;
  out.ring = best.ring;
  out.stencil_size = best.size;
  out.too_coarse = best.too_coarse;
  out.coeffs.assign(best.coeffs, best.coeffs + num_coeffs(best.degree));
}

Vec3 SurfaceFitter::Impl::fitted_normal(int v) const {
  const VertexFit& f = fits[v];
  const double a = f.degree_used >= 1 ? f.coeffs[1] : 0.0;
  const double b = f.degree_used >= 1 ? f.coeffs[2] : 0.0;
  return (f.w - a * f.t1 - b * f.t2) / std::sqrt(1 + a * a + b * b);
}

// §3 fallback for deg_out <= 1: degree-1 fits of the gradient field implied by neighbour
// normals; Hessian = symmetrised gradient of those fits.
HeightDerivatives SurfaceFitter::Impl::gradient_fallback(int v) const {
  const VertexFit& fv = fits[v];
  HeightDerivatives g;
  if (fv.degree_used >= 1) {
    g.fu = fv.coeffs[1];
    g.fv = fv.coeffs[2];
  }
  std::vector<int> ring;
  auto add_ring = [&](int c) {
    for (int k = adj.vv_offset[c]; k < adj.vv_offset[c + 1]; ++k) {
      const int j = adj.vv[k];
      if (j != v && std::find(ring.begin(), ring.end(), j) == ring.end()) ring.push_back(j);
    }
  };
  add_ring(v);
  if (ring.size() < 5) {
    const size_t n1 = ring.size();
    for (size_t i = 0; i < n1; ++i) add_ring(ring[i]);
  }
  const int m_max = std::min<int>(static_cast<int>(ring.size()), kMaxStencil);
  std::vector<double> u(m_max + 1), vv(m_max + 1), gu(m_max + 1), gv(m_max + 1), w(m_max + 1),
      gam(m_max + 1);
  int m = 0;
  for (int i = 0; i < m_max; ++i) {
    const int j = ring[i];
    const Vec3 nj = fitted_normal(j);
    const double nw = nj.dot(fv.w);
    if (!(nw > 1e-3)) continue;
    const Vec3 d = pts[j] - pts[v];
    u[m] = d.dot(fv.t1);
    vv[m] = d.dot(fv.t2);
    gu[m] = -nj.dot(fv.t1) / nw;
    gv[m] = -nj.dot(fv.t2) / nw;
    gam[m] = nw;
    ++m;
  }
  compute_weights(u.data(), vv.data(), gam.data(), m, 1, w.data());
  u[m] = vv[m] = 0;
  gu[m] = g.fu;
  gv[m] = g.fv;
  w[m] = 10.0;  // §1.6 weight at distance 0 for d = 1
  ++m;
  LocalFit solver;
  if (solver.factor(u.data(), vv.data(), w.data(), m, 1, false) < 1) return g;
  double cu[kMaxCoeffs], cv[kMaxCoeffs];
  solver.solve(gu.data(), false, cu);
  solver.solve(gv.data(), false, cv);
  if (fv.degree_used < 1) {
    g.fu = cu[0];
    g.fv = cv[0];
  }
  g.fuu = cu[1];
  g.fuv = 0.5 * (cu[2] + cv[1]);
  g.fvv = cv[2];
  return g;
}

bool SurfaceFitter::Impl::newton(int f, const Vec3& p, double xi[3], double& s) const {
  const auto& t = adj.faces[f];
  const Vec3 &x1 = pts[t[0]], &x2 = pts[t[1]], &x3 = pts[t[2]];
  const Vec3 &n1 = fits[t[0]].w, &n2 = fits[t[1]].w, &n3 = fits[t[2]].w;
  double a = 0, b = 0;  // xi2, xi3
  s = 0;
  for (int it = 0; it < 5; ++it) {
    const double a0 = 1 - a - b;
    const Vec3 y1 = x1 + s * n1, y2 = x2 + s * n2, y3 = x3 + s * n3;
    const Vec3 r = a0 * y1 + a * y2 + b * y3 - p;
    const Vec3 c1 = y2 - y1, c2 = y3 - y1, c3 = a0 * n1 + a * n2 + b * n3;
    const Vec3 c23 = c2.cross(c3), c31 = c3.cross(c1), c12 = c1.cross(c2);
    const double det = c1.dot(c23);
    if (!(std::abs(det) > 0) || !std::isfinite(det)) return false;
    // Cramer: delta = -J^-1 r, rows of J^-1 are (c2 x c3, c3 x c1, c1 x c2)/det.
    const double da = -c23.dot(r) / det, db = -c31.dot(r) / det, ds = -c12.dot(r) / det;
    a += da;
    b += db;
    s += ds;
    if (da * da + db * db + ds * ds < 1e-24) break;
  }
  xi[0] = 1 - a - b;
  xi[1] = a;
  xi[2] = b;
  return std::isfinite(a) && std::isfinite(b) && std::isfinite(s);
}

Location SurfaceFitter::Impl::locate_impl(int near, const Vec3& p) const {
  Location best;
  best.bary = Eigen::Vector3d(1, 0, 0);
  double best_out = std::numeric_limits<double>::infinity(), best_s = best_out;
  int best_face = -1;
  auto better = [](double out, double s, double bo, double bs) {
    const bool in = out <= kTau, bin = bo <= kTau;
    if (in != bin) return in;
    return in ? std::abs(s) < std::abs(bs) : out < bo;
  };
  double bxi[3] = {1, 0, 0};
  auto test = [&](int f) {
    double xi[3], s;
    if (!newton(f, p, xi, s)) return;
    const double out = std::max(0.0, -std::min({xi[0], xi[1], xi[2]}));
    if (best_face < 0 || better(out, s, best_out, best_s)) {
      best_face = f;
      best_out = out;
      best_s = s;
      std::copy(xi, xi + 3, bxi);
    }
  };
  // 1-ring in rotation order, first containing triangle wins.
  for (int k = adj.vf_offset[near]; k < adj.vf_offset[near + 1]; ++k) {
    test(adj.vf[k]);
    if (best_out <= kTau) break;
  }
  if (!(best_out <= kTau)) {  // 2-ring: keep the best
    // Each face once [ours]: the neighbours' fans overlap (a valence-6 2-ring lists 36 faces,
    // 12 of them new), and testing a face again cannot change the best (ties keep the first),
    // so skipping the repeats gives the same location. Rings of more than kDedup faces (lat-long
    // poles) are tested as listed.
    constexpr int kDedup = 96;
    int listed = 0;
    for (int k = adj.vv_offset[near]; k < adj.vv_offset[near + 1]; ++k) {
      const int nb = adj.vv[k];
      listed += adj.vf_offset[nb + 1] - adj.vf_offset[nb];
    }
    const int ring1 = adj.vf_offset[near + 1] - adj.vf_offset[near];
    if (listed + ring1 <= kDedup) {
      std::array<int, kDedup> seen;
      std::copy(adj.vf.begin() + adj.vf_offset[near], adj.vf.begin() + adj.vf_offset[near + 1],
                seen.begin());
      int n_seen = ring1;
      for (int k = adj.vv_offset[near]; k < adj.vv_offset[near + 1]; ++k) {
        const int nb = adj.vv[k];
        for (int q = adj.vf_offset[nb]; q < adj.vf_offset[nb + 1]; ++q) {
          const int f = adj.vf[q];
          if (std::find(seen.begin(), seen.begin() + n_seen, f) != seen.begin() + n_seen) continue;
          seen[static_cast<size_t>(n_seen++)] = f;
          test(f);
        }
      }
    } else {
      for (int k = adj.vv_offset[near]; k < adj.vv_offset[near + 1]; ++k) {
        const int nb = adj.vv[k];
        for (int q = adj.vf_offset[nb]; q < adj.vf_offset[nb + 1]; ++q) test(adj.vf[q]);
      }
    }
  }
  if (best_face < 0) {
    best.fallback = true;
    best.outside = std::numeric_limits<double>::infinity();
    // Degenerate neighbourhood: snap to the vertex itself through any incident face.
    if (adj.vf_offset[near] < adj.vf_offset[near + 1]) {
      const int f = adj.vf[adj.vf_offset[near]];
      best.face = FaceHandle(f);
      for (int i = 0; i < 3; ++i) best.bary[i] = adj.faces[f][i] == near ? 1.0 : 0.0;
    }
    return best;
  }
  best.face = FaceHandle(best_face);
  best.outside = best_out;
  best.fallback = best_out > kTau;
  double sum = 0;
  for (int i = 0; i < 3; ++i) sum += (bxi[i] = std::max(bxi[i], 0.0));
  if (!(sum > 0)) {
    bxi[0] = 1;
    bxi[1] = bxi[2] = 0;
    sum = 1;
  }
  best.bary = Eigen::Vector3d(bxi[0], bxi[1], bxi[2]) / sum;
  best.height = best_s;
  return best;
}

Location SurfaceFitter::Impl::locate_copies(int near, const Vec3& p) const {
  Location best = locate_impl(near, p);
  if (next_copy.empty()) return best;
  for (int c = next_copy[static_cast<size_t>(near)]; c != near; c = next_copy[static_cast<size_t>(c)]) {
    const Location l = locate_impl(c, p);
    const bool in = l.outside <= kTau, bin = best.outside <= kTau;
    if (in != bin ? in : (in ? std::abs(l.height) < std::abs(best.height) : l.outside < best.outside))
      best = l;
  }
  return best;
}

Vec3 SurfaceFitter::Impl::blend(const Location& loc) const {
  const auto& t = adj.faces[loc.face.idx()];
  const Vec3 p = loc.bary[0] * pts[t[0]] + loc.bary[1] * pts[t[1]] + loc.bary[2] * pts[t[2]];
  Vec3 q = Vec3::Zero();
  for (int i = 0; i < 3; ++i)
    if (loc.bary[i] != 0) q += loc.bary[i] * fits[t[i]].eval(p);
  return q;
}

// ---------------------------------------------------------------------------------------------

SurfaceFitter::SurfaceFitter(const TriMesh& mesh, const FitOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->source_vertices = mesh.n_vertices();
  if (options.one_sided && features::has_interior_features(mesh)) {
    std::vector<int> source;
    impl_->mesh = features::cut_along_features(mesh, &source);
    // Rings of copies: each input vertex's copies point to the next one.
    auto& next = impl_->next_copy;
    next.resize(source.size());
    std::vector<int> last(mesh.n_vertices());
    for (size_t i = 0; i < last.size(); ++i) last[i] = static_cast<int>(i), next[i] = static_cast<int>(i);
    for (size_t i = last.size(); i < source.size(); ++i) {
      const auto s0 = static_cast<size_t>(source[i]);
      next[i] = next[static_cast<size_t>(last[s0])];
      next[static_cast<size_t>(last[s0])] = static_cast<int>(i);
      last[s0] = static_cast<int>(i);
    }
  } else {
    impl_->mesh = mesh;
  }
  impl_->opt = options;
  impl_->build();
}
SurfaceFitter::~SurfaceFitter() = default;
SurfaceFitter::SurfaceFitter(SurfaceFitter&&) noexcept = default;
SurfaceFitter& SurfaceFitter::operator=(SurfaceFitter&&) noexcept = default;

const TriMesh& SurfaceFitter::mesh() const { return impl_->mesh; }
size_t SurfaceFitter::source_vertices() const { return impl_->source_vertices; }
const FitOptions& SurfaceFitter::options() const { return impl_->opt; }
const VertexFit& SurfaceFitter::fit(VertexHandle v) const { return impl_->fits[v.idx()]; }
FitStats SurfaceFitter::stats() const { return impl_->stats; }
double SurfaceFitter::mean_edge_length() const { return impl_->mean_edge; }
Vec3 SurfaceFitter::normal(VertexHandle v) const { return impl_->fitted_normal(v.idx()); }
Vec3 SurfaceFitter::frame_normal(VertexHandle v) const { return impl_->fits[v.idx()].w; }

Differential SurfaceFitter::differential(VertexHandle v) const {
  const VertexFit& f = impl_->fits[v.idx()];
  HeightDerivatives g;
  if (f.degree_used >= 2) {
    g = {f.coeffs[1], f.coeffs[2], f.coeffs[3], f.coeffs[4], f.coeffs[5]};
  } else {
    g = impl_->gradient_fallback(v.idx());
  }
  const GlobalCurvature c = curvature_in_frame(g, f.t1, f.t2, f.w);
  Differential d;
  d.normal = c.normal;
  d.H = c.H;
  d.K = c.K;
  d.k1 = c.k1;
  d.k2 = c.k2;
  d.d1 = c.d1;
  d.d2 = c.d2;
  d.degree_used = f.degree_used;
  return d;
}

Vec3 SurfaceFitter::evaluate(FaceHandle f, const Eigen::Vector3d& bary) const {
  Location loc;
  loc.face = f;
  loc.bary = bary;
  return impl_->blend(loc);
}

Vec3 SurfaceFitter::evaluate_edge(VertexHandle a, VertexHandle b, double t) const {
  const VertexFit &fa = impl_->fits[a.idx()], &fb = impl_->fits[b.idx()];
  const Vec3 p = (1 - t) * fa.origin + t * fb.origin;
  if (t == 0) return fa.eval(p);
  if (t == 1) return fb.eval(p);
  return (1 - t) * fa.eval(p) + t * fb.eval(p);
}

Location SurfaceFitter::locate(VertexHandle near, const Vec3& p) const {
  Location loc = impl_->locate_copies(near.idx(), p);
  if (loc.fallback) impl_->fallbacks.fetch_add(1, std::memory_order_relaxed);
  return loc;
}

Location SurfaceFitter::locate_global(const Vec3& p) const {
  Impl& m = *impl_;
  std::call_once(m.grid_once, [&] {
    m.grid = std::make_unique<VertexGrid>(m.pts, std::max(m.mean_edge, 1e-300));
  });
  thread_local std::vector<int> cand;  // reused: one query per located point
  m.grid->nearest(p, 1, cand);
  if (cand.empty()) throw InvalidInput("SurfaceFitter::locate_global: empty mesh");
  const int first = cand[0];
  Location loc = m.locate_copies(first, p);
  if (loc.fallback) {
    m.grid->nearest(p, 12, cand);
    for (int c : cand) {
      if (c == first) continue;
      Location l2 = m.locate_copies(c, p);
      if (l2.outside < loc.outside) loc = l2;
      if (!loc.fallback) break;
    }
  }
  // The nearest input vertex lies on the reconstruction, so a location whose surface point is
  // farther from p than that vertex is not p's closest [ours]. On a coarse, curved mesh the
  // prisms of the nearest vertex's triangles can hold p far up their fitted normals
  // (decimated bunny, 606 vertices: points 0.05-0.17 mean edges from the input's facets were
  // placed, and measured, 1-3 edges away). Then the 12 nearest vertices' locations compete by
  // the distance of their surface points, and the vertex itself is the last resort.
  const double to_vertex = (m.pts[static_cast<size_t>(first)] - p).norm();
  if (loc.face.is_valid() && (m.blend(loc) - p).norm() > to_vertex) {
    double best = (m.blend(loc) - p).norm();
    m.grid->nearest(p, 12, cand);
    for (int c : cand) {
      const Location l2 = m.locate_copies(c, p);
      if (!l2.face.is_valid()) continue;
      const double d = (m.blend(l2) - p).norm();
      if (d < best) best = d, loc = l2;
    }
    if (best > to_vertex && m.adj.vf_offset[first] < m.adj.vf_offset[first + 1]) {
      const int f = m.adj.vf[static_cast<size_t>(m.adj.vf_offset[first])];
      loc.face = FaceHandle(f);
      loc.outside = 0;
      loc.fallback = false;
      for (int i = 0; i < 3; ++i) loc.bary[i] = m.adj.faces[f][i] == first ? 1.0 : 0.0;
      loc.height = (p - m.pts[static_cast<size_t>(first)]).dot(m.fits[static_cast<size_t>(first)].w);
    }
  }
  if (loc.fallback) m.fallbacks.fetch_add(1, std::memory_order_relaxed);
  return loc;
}

Location SurfaceFitter::locate_from(FaceHandle start, const Vec3& p) const {
  const Impl& m = *impl_;
  // The face of vertex a other than f that has vertex b (-1 at a boundary of the mesh).
  auto across = [&](int f, int a, int b) {
    for (int k = m.adj.vf_offset[a]; k < m.adj.vf_offset[a + 1]; ++k) {
      const int g = m.adj.vf[k];
      if (g == f) continue;
      const auto& t = m.adj.faces[g];
      if (t[0] == b || t[1] == b || t[2] == b) return g;
    }
    return -1;
  };
  int f = start.idx(), prev = -1;
  double xi[3] = {1, 0, 0};
  for (int step = 0; step < 100000; ++step) {  // a walk visits each face at most a few times
    const auto& t = m.adj.faces[f];
    const Vec3 &a = m.pts[t[0]], &b = m.pts[t[1]], &c = m.pts[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    const double nn = n.squaredNorm();
    if (!(nn > 0)) break;
    xi[0] = n.dot((c - b).cross(p - b)) / nn;  // flat barycentrics of p's projection
    xi[1] = n.dot((a - c).cross(p - c)) / nn;
    xi[2] = 1 - xi[0] - xi[1];
    const int k = static_cast<int>(std::min_element(xi, xi + 3) - xi);
    if (xi[k] >= -1e-12) break;
    const int g = across(f, t[(k + 1) % 3], t[(k + 2) % 3]);
    if (g < 0 || g == prev) break;  // a boundary of the sheet, or back and forth on an edge
    prev = f;
    f = g;
  }
  const int k = static_cast<int>(std::max_element(xi, xi + 3) - xi);
  Location loc = m.locate_impl(m.adj.faces[f][static_cast<size_t>(k)], p);
  if (loc.fallback) m.fallbacks.fetch_add(1, std::memory_order_relaxed);
  return loc;
}

Vec3 SurfaceFitter::project(VertexHandle near, const Vec3& p) const {
  const Location loc = locate(near, p);
  return loc.face.is_valid() ? impl_->blend(loc) : impl_->pts[near.idx()];
}

Vec3 SurfaceFitter::project_global(const Vec3& p) const {
  const Location loc = locate_global(p);
  return loc.face.is_valid() ? impl_->blend(loc) : p;
}

Vec3 SurfaceFitter::project_linear(VertexHandle near, const Vec3& p) const {
  const Location loc = locate(near, p);
  if (!loc.face.is_valid()) return impl_->pts[near.idx()];
  const auto& t = impl_->adj.faces[loc.face.idx()];
  return loc.bary[0] * impl_->pts[t[0]] + loc.bary[1] * impl_->pts[t[1]] +
         loc.bary[2] * impl_->pts[t[2]];
}

int64_t SurfaceFitter::fallback_count() const {
  return impl_->fallbacks.load(std::memory_order_relaxed);
}

}  // namespace remesh::fitting

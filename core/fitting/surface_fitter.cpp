#include "core/fitting/surface_fitter.h"
#include "core/fitting/detail/surface_fitter_impl.h"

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

namespace detail {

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

}  // namespace detail

using detail::BuildContext;
using detail::Candidate;
using detail::kChunk;
using detail::StencilCache;
using geometry::Frame;

Vec3 VertexFit::eval(const Vec3& p) const {
  const Vec3 d = p - origin;
  const double u = d.dot(t1), v = d.dot(t2);
  const double f = coeffs.empty() ? 0.0 : eval_height(coeffs.data(), degree_used, u, v);
  return origin + u * t1 + v * t2 + f * w;
}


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

}  // namespace remesh::fitting

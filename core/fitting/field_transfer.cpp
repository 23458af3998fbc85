#include "core/fitting/field_transfer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/fitting/local_fit.h"
#include "core/fitting/stencil.h"
#include "core/mesh/position_key.h"
#include "core/util/errors.h"
#include "core/util/parallel.h"

namespace remesh::fitting {

struct FieldTransfer::Impl {
  const SurfaceFitter* fitter = nullptr;
  VertexFields fields;       // rows for the fitter's mesh (cut copies included)
  int channels = 0;
  int degree = 0;
  int ncoef = 0;
  std::vector<double> coeffs;  // vertex-major: channels x ncoef per vertex
  // The exact positions of the source vertices.
  std::unordered_map<PositionKey, int, PositionKeyHash> vertex_at;
  void fit_all(int threads);
  void blend(const Location& loc, const Vec3& x, double* r) const;

  /// `st` and `used` are the calling thread's scratch.
  void fit_vertex(int j, StencilBuilder& sb, std::vector<int>& st, std::vector<int>& used,
                  LocalFit& solver);
  void finish(double* values) const;
};

void FieldTransfer::Impl::fit_vertex(int j, StencilBuilder& sb, std::vector<int>& st,
                                     std::vector<int>& used, LocalFit& solver) {
  const VertexFit& fit = fitter->fit(VertexHandle(j));
  const TriMesh& m = fitter->mesh();
  double* out = coeffs.data() + static_cast<size_t>(j) * static_cast<size_t>(channels * ncoef);
  std::fill(out, out + channels * ncoef, 0.0);
  sb.build(j, std::max(fit.ring, 1.0), st, kMaxStencil);
  double u[kMaxRows], v[kMaxRows], g[kMaxRows], w[kMaxRows], f[kMaxRows];
  int rows = 0;
  used.clear();  // the stencil points on this side, in row order
  for (int k : st) {
    if (!(fitter->frame_normal(VertexHandle(k)).dot(fit.w) > 0)) continue;  // the far side
    const Vec3 d = m.point(VertexHandle(k)) - fit.origin;
    u[rows] = d.dot(fit.t1);
    v[rows] = d.dot(fit.t2);
    g[rows] = 1.0;
    used.push_back(k);
    if (++rows == kMaxStencil) break;
  }
  if (rows == 0) return;
  compute_weights(u, v, g, rows, degree, w);
  if (solver.factor(u, v, w, rows, degree, true) == 0) return;
  const double* fj = fields.row(static_cast<size_t>(j));
  for (int c = 0; c < channels; ++c) {
    for (int r = 0; r < rows; ++r) f[r] = fields.row(static_cast<size_t>(used[r]))[c] - fj[c];
    solver.solve(f, true, out + c * ncoef);
  }
}

void FieldTransfer::Impl::finish(double* r) const {
  if (fields.color)
    for (int c = 0; c < 4; ++c) r[c] = std::clamp(r[c], 0.0, 1.0);
  if (fields.normal) {
    double* n = r + fields.normal_column();
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0)
      for (int c = 0; c < 3; ++c) n[c] /= len;
  }
}

FieldTransfer::FieldTransfer(const SurfaceFitter& reference, const VertexFields& fields,
                             int threads)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.fitter = &reference;
  if (fields.size() != reference.source_vertices())
    throw InvalidInput("attributes: " + std::to_string(fields.size()) + " rows for a mesh of " +
                       std::to_string(reference.source_vertices()) + " vertices");
  const TriMesh& m = reference.mesh();
  if (m.n_vertices() == fields.size()) {
    s.fields = fields;
  } else {  // the cut mesh: its first vertices are the source's, copies at the same positions
    std::vector<Vec3> pts(fields.size());
    for (size_t i = 0; i < pts.size(); ++i) pts[i] = m.point(VertexHandle(static_cast<int>(i)));
    s.fields = fields_by_position(fields, pts, m);
  }
  for (size_t i = 0; i < fields.size(); ++i) {
    const Vec3& p = m.point(VertexHandle(static_cast<int>(i)));
    s.vertex_at.emplace(PositionKey(p), static_cast<int>(i));
  }
  s.fit_all(threads);
}

FieldTransfer::FieldTransfer(const SurfaceFitter& reference, const VertexFields& fields,
                             int threads, PerCopy)
    : impl_(std::make_unique<Impl>()) {
  Impl& s = *impl_;
  s.fitter = &reference;
  const TriMesh& m = reference.mesh();
  if (fields.size() != m.n_vertices())
    throw InvalidInput("attributes: " + std::to_string(fields.size()) + " rows for a mesh of " +
                       std::to_string(m.n_vertices()) + " vertices");
  s.fields = fields;
  s.fit_all(threads);
}

void FieldTransfer::Impl::fit_all(int threads) {
  channels = fields.channels();
  degree = fitter->options().degree;
  ncoef = num_coeffs(degree);
  if (channels == 0) return;
  const MeshAdjacency adj = MeshAdjacency::build(fitter->mesh());
  const int nv = adj.num_vertices();
  coeffs.resize(static_cast<size_t>(nv) * static_cast<size_t>(channels * ncoef));
  parallel_chunks(nv, threads, 256, [&](int64_t b, int64_t e, int) {
    StencilBuilder sb(adj);
    std::vector<int> st, used;
    auto solver = std::make_unique<LocalFit>();
    for (int64_t j = b; j < e; ++j) fit_vertex(static_cast<int>(j), sb, st, used, *solver);
  });
}

FieldTransfer::~FieldTransfer() = default;

void FieldTransfer::at(const Vec3& x, double* r) const {
  const Impl& s = *impl_;
  const int k = s.channels;
  if (k == 0) return;
  if (const auto it = s.vertex_at.find(PositionKey(x)); it != s.vertex_at.end()) {
    std::memcpy(r, s.fields.row(static_cast<size_t>(it->second)), static_cast<size_t>(k) * sizeof(double));
    return;
  }
  s.blend(s.fitter->locate_global(x), x, r);
}

void FieldTransfer::at_from(const Vec3& x, FaceHandle start, double* r) const {
  const Impl& s = *impl_;
  const int k = s.channels;
  if (k == 0) return;
  const Location loc = s.fitter->locate_from(start, x);
  if (loc.face.is_valid())
    for (auto v : s.fitter->mesh().fv_range(loc.face))
      if (s.fitter->mesh().point(v) == x) {
        std::memcpy(r, s.fields.row(static_cast<size_t>(v.idx())), static_cast<size_t>(k) * sizeof(double));
        return;
      }
  s.blend(loc, x, r);
}

void FieldTransfer::Impl::blend(const Location& loc, const Vec3& x, double* r) const {
  const Impl& s = *this;
  const int k = channels;
  std::fill(r, r + k, 0.0);
  if (!loc.face.is_valid()) return;
  const TriMesh& m = s.fitter->mesh();
  // A point outside the triangle it was located in (beyond the mesh's boundary or a seam: the
  // barycentrics were clamped) is evaluated at the clamped point, so the fits are not
  // extrapolated past the sheet's edge.
  Vec3 at = x;
  if (loc.outside > 1e-9) {
    at = Vec3::Zero();
    int k = 0;
    for (auto vh : m.fv_range(loc.face)) at += loc.bary[k++] * m.point(vh);
  }
  int i = 0;
  for (auto vh : m.fv_range(loc.face)) {
    const double b = loc.bary[i++];
    if (b == 0) continue;
    const int j = vh.idx();
    const VertexFit& fit = s.fitter->fit(vh);
    const Vec3 d = at - fit.origin;
    const double u = d.dot(fit.t1), v = d.dot(fit.t2);
    const double* fj = s.fields.row(static_cast<size_t>(j));
    const double* cj = s.coeffs.data() + static_cast<size_t>(j) * static_cast<size_t>(k * s.ncoef);
    for (int c = 0; c < k; ++c) r[c] += b * (fj[c] + eval_height(cj + c * s.ncoef, s.degree, u, v));
  }
  s.finish(r);
}

VertexFields FieldTransfer::at_vertices(const TriMesh& mesh) const {
  const VertexFields& f = impl_->fields;
  VertexFields out;
  out.color = f.color;
  out.uv = f.uv;
  out.normal = f.normal;
  if (out.empty()) return out;
  out.values.resize(mesh.n_vertices() * static_cast<size_t>(out.channels()));
  parallel_for(static_cast<int64_t>(mesh.n_vertices()), impl_->fitter->options().threads,
               [&](int64_t b, int64_t e) {
                 for (int64_t v = b; v < e; ++v)
                   at(mesh.point(VertexHandle(static_cast<int>(v))), out.row(static_cast<size_t>(v)));
               });
  return out;
}

}  // namespace remesh::fitting

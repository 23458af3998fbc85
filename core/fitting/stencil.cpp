#include "core/fitting/stencil.h"

#include <algorithm>
#include <cmath>

namespace remesh::fitting {

MeshAdjacency MeshAdjacency::build(const TriMesh& mesh) {
  MeshAdjacency a;
  const int nv = static_cast<int>(mesh.n_vertices());
  a.faces.resize(mesh.n_faces());
  for (auto f : mesh.faces()) {
    int i = 0;
    for (auto v : mesh.fv_range(f)) a.faces[f.idx()][i++] = v.idx();
  }
  a.vv_offset.assign(nv + 1, 0);
  a.vf_offset.assign(nv + 1, 0);
  for (auto v : mesh.vertices()) {
    int nn = 0, nf = 0;
    for (auto h : mesh.voh_range(v)) {
      ++nn;
      if (!mesh.is_boundary(h)) ++nf;
    }
    a.vv_offset[v.idx() + 1] = nn;
    a.vf_offset[v.idx() + 1] = nf;
  }
  for (int i = 0; i < nv; ++i) {
    a.vv_offset[i + 1] += a.vv_offset[i];
    a.vf_offset[i + 1] += a.vf_offset[i];
  }
  a.vv.resize(a.vv_offset[nv]);
  a.vf.resize(a.vf_offset[nv]);
  for (auto v : mesh.vertices()) {
    int* pv = &a.vv[a.vv_offset[v.idx()]];
    int* pf = &a.vf[a.vf_offset[v.idx()]];
    // Start the rotation at the boundary (if any) so one-sided fans are contiguous.
    auto h0 = mesh.halfedge_handle(v);
    if (!h0.is_valid()) continue;
    auto h = h0;
    do {
      *pv++ = mesh.to_vertex_handle(h).idx();
      if (!mesh.is_boundary(h)) *pf++ = mesh.face_handle(h).idx();
      h = mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h));  // cw rotation
    } while (h != h0);
  }
  return a;
}

double default_ring(int degree, bool noisy) {
  return noisy ? 0.5 * degree + 1.0 : 0.5 * (degree + 1);
}

int min_points(int degree) {
  static constexpr int kMin[] = {1, 5, 9, 15, 23, 32, 42};
  return kMin[std::clamp(degree, 0, 6)];
}

StencilBuilder::StencilBuilder(const MeshAdjacency& adjacency)
    : adj_(&adjacency), stamp_(adjacency.num_vertices(), 0) {
  all_.reserve(256);
}

void StencilBuilder::build(int v, double ring, std::vector<int>& out, int max_points) {
  out.clear();
  if (gen_ >= 0xfffffff0u) {
    std::fill(stamp_.begin(), stamp_.end(), 0u);
    gen_ = 0;
  }
  const uint32_t in_r = ++gen_;    // member of R (the integer ring)
  const uint32_t in_half = ++gen_;  // added by the half ring
  const int layers = static_cast<int>(std::floor(ring + 1e-9));
  const bool half = ring - layers > 0.25;
  all_.clear();
  layer_start_.clear();
  all_.push_back(v);
  stamp_[v] = in_r;
  size_t layer_begin = 0;
  for (int l = 0; l < layers; ++l) {
    const size_t layer_end = all_.size();
    layer_start_.push_back(layer_end);
    for (size_t i = layer_begin; i < layer_end; ++i) {
      const int u = all_[i];
      for (int k = adj_->vv_offset[u]; k < adj_->vv_offset[u + 1]; ++k) {
        const int w = adj_->vv[k];
        if (stamp_[w] != in_r) {
          stamp_[w] = in_r;
          all_.push_back(w);
        }
      }
    }
    layer_begin = layer_end;
    if (layer_begin == all_.size()) break;  // the component is exhausted
  }
  if (half) {
    const size_t nr = all_.size();
    layer_start_.push_back(nr);
    for (size_t i = 0; i < nr; ++i) {
      const int u = all_[i];
      for (int k = adj_->vf_offset[u]; k < adj_->vf_offset[u + 1]; ++k) {
        const auto& t = adj_->faces[adj_->vf[k]];
        int count = 0, other = -1;
        for (int x : t) {
          if (stamp_[x] == in_r)
            ++count;
          else
            other = x;
        }
        if (count == 2 && stamp_[other] != in_half) {
          stamp_[other] = in_half;
          all_.push_back(other);
        }
      }
    }
  }
  const size_t cap = static_cast<size_t>(std::max(max_points, 0));
  if (all_.size() - 1 <= cap) {
    out.assign(all_.begin() + 1, all_.end());
    return;
  }
  // Truncation: whole layers while they fit, then an evenly spaced subset of the layer that
  // overflows (discovery order follows the rotation around the layer), so that a
  // high-valence vertex keeps points all around it instead of one wedge.
  layer_start_.push_back(all_.size());
  for (size_t l = 0; l + 1 < layer_start_.size(); ++l) {
    const size_t b = std::max<size_t>(layer_start_[l], 1), e = layer_start_[l + 1];
    if (b >= e) continue;
    const size_t room = cap - out.size();
    if (e - b <= room) {
      out.insert(out.end(), all_.begin() + static_cast<std::ptrdiff_t>(b),
                 all_.begin() + static_cast<std::ptrdiff_t>(e));
      continue;
    }
    for (size_t k = 0; k < room; ++k) out.push_back(all_[b + k * (e - b) / room]);
    break;
  }
}

}  // namespace remesh::fitting

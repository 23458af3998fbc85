#pragma once
/// @file surface_fitter_impl.h
/// SurfaceFitter's state, shared by its two source files: surface_fitter.cpp (the fits) and
/// surface_fitter_locate.cpp (locating points, evaluation and projection, §2.3). Not a public
/// header.

#include <atomic>
#include <memory>
#include <mutex>
#include <vector>

#include "core/fitting/curvature.h"
#include "core/fitting/stencil.h"
#include "core/fitting/surface_fitter.h"
#include "core/fitting/vertex_grid.h"
#include "core/geometry/frame.h"
#include "core/util/parallel.h"

namespace remesh::fitting {

namespace detail {
struct BuildContext;  ///< per-thread scratch for building fits (surface_fitter.cpp)
struct StencilCache;  ///< pass 1's stencils, reused by the refinement passes
struct Candidate;     ///< one degree's fit of a vertex
/// §2.3 classification tolerance: a triangle contains a point when its outside distance is
/// at most this.
inline constexpr double kTau = 1e-6;
}  // namespace detail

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
  void fit_all(const std::vector<Vec3>& normals, std::vector<std::unique_ptr<detail::BuildContext>>& ctx,
               detail::StencilCache& cache);
  void fit_vertex(int v, const std::vector<Vec3>& normals, detail::BuildContext& c, detail::StencilCache& cache);
  int fit_stencil(int v, const geometry::Frame& fr, const std::vector<Vec3>& normals, detail::BuildContext& c,
                  detail::Candidate& out) const;
  Vec3 fitted_normal(int v) const;
  HeightDerivatives gradient_fallback(int v) const;
  bool newton(int f, const Vec3& p, double xi[3], double& s) const;
  Location locate_impl(int near, const Vec3& p) const;
  /// locate_impl from `near` and from the other copies of its input vertex (cut mesh).
  Location locate_copies(int near, const Vec3& p) const;
  Vec3 blend(const Location& loc) const;
  int threads() const { return resolve_threads(opt.threads); }
};

}  // namespace remesh::fitting

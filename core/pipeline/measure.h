#pragma once
/// @file measure.h
/// Per-iteration metrics of docs/ARCHITECTURE.md §4, reusable by every stage.

#include <array>
#include <string>

#include "core/fitting/surface_fitter.h"
#include "core/mesh/tri_mesh.h"
#include "core/pipeline/metrics.h"
#include "core/shapes/implicit_surface.h"

namespace remesh::pipeline {

/// What measure() compares the mesh with.
struct MeasureContext {
  /// WALF of the job's input mesh (dist_to_input_*); null: those fields stay 0.
  const fitting::SurfaceFitter* input_fitter = nullptr;
  /// Analytic reference surface (ref_* fields); null: no `ref` group.
  const shapes::ImplicitSurface* reference = nullptr;
  fitting::FitOptions fit;  ///< fits built on the measured mesh for normals/curvatures
  /// Also faceted_dist_max: the largest distance of points inside the triangles to the input's
  /// reconstruction (jobs with a sizing tolerance).
  bool faceted = false;
};

/// Sample points inside triangle (a, b, c) where a flat triangle is farthest from a curved
/// surface through its corners: the centroid, the edge midpoints and the points (4, 1, 1)/6.
std::array<Vec3, 7> face_samples(const Vec3& a, const Vec3& b, const Vec3& c);

/// Quality fields (quality_report), distance to the input's WALF (project_global), and with a
/// reference: ref_dist = |x - cp(x)|, normal/H/K errors of a degree-`fit.degree` fit of the
/// measured mesh at cp(x_v). `current_fitter`, when given, must be built on `mesh` with the
/// context's fit options and is reused instead of building one.
IterationMetrics measure(const TriMesh& mesh, const MeasureContext& context,
                         const std::string& stage, int iteration, double elapsed_s,
                         double max_displacement = 0,
                         const fitting::SurfaceFitter* current_fitter = nullptr);

/// The ref_* group alone (see measure()).
ReferenceMetrics reference_metrics(const TriMesh& mesh, const shapes::ImplicitSurface& reference,
                                   const fitting::SurfaceFitter& fitter_on_mesh);

}  // namespace remesh::pipeline

#pragma once
/// @file metrics.h
/// Per-iteration metrics: the same names in the proto, the CLI's JSON Lines and the logs
/// (docs/ARCHITECTURE.md §4).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/evolve/evolve_metrics.h"

namespace remesh::pipeline {

/// Accuracy against an analytic reference surface (normals/curvatures from our own fits).
struct ReferenceMetrics {
  double ref_dist_max = 0, ref_dist_rms = 0;
  double ref_normal_err_max = 0;       ///< max |n_fit - n_exact|
  double ref_mean_curv_err_max = 0;    ///< max |H_fit - H_exact|
  double ref_gauss_curv_err_max = 0;   ///< max |K_fit - K_exact|
  /// References with creases: the largest distance of a feature vertex to the exact creases
  /// (normal and curvature errors then leave feature vertices out).
  std::optional<double> ref_feature_dist_max;
  /// Largest distance of points inside the triangles (pipeline::face_samples) to the exact
  /// surface: the faceted output's geometric error.
  double ref_faceted_dist_max = 0;
};

/// Extra fields of the mean-curvature-flow stage (defined with the stage, core/evolve).
using EvolveMetrics = evolve::EvolveMetrics;

struct IterationMetrics {
  std::string stage;  ///< "input", "untangle", "optimize", "adapt", "refine", "evolve", "summary"
  int iteration = 0;
  int64_t vertices = 0, faces = 0;
  double min_angle_deg = 0, max_angle_deg = 0;
  int valence_min = 0, valence_max = 0;
  int64_t folded = 0;
  int64_t feature_edges = 0;  ///< edges of the feature model (creases, explicit, boundary)
  /// Jobs with a sizing tolerance: the largest distance of points inside the triangles to the
  /// reconstruction of the job's input (the estimate of ref_faceted_dist_max).
  std::optional<double> faceted_dist_max;
  double energy = 0;
  double max_displacement = 0;
  double dist_to_input_max = 0, dist_to_input_rms = 0;  ///< to the WALF of the job's input
  double elapsed_s = 0;
  int64_t repaired = 0;  ///< input record: repair actions taken (RepairReport::actions)
  /// Input and summary records only: intersecting face pairs of the (linear) mesh,
  /// quality::count_self_intersections.
  std::optional<int64_t> self_intersections;
  std::optional<ReferenceMetrics> ref;
  std::optional<EvolveMetrics> evolve;
};

struct StageTiming {
  std::string stage;
  double seconds = 0;
  int iterations = 0;
};

/// One JSON object on one line (no trailing newline); optional groups only when present.
std::string to_json(const IterationMetrics& m);
/// The summary line: the metrics plus "status" and "timings".
std::string to_json(const IterationMetrics& m, const std::string& status,
                    const std::vector<StageTiming>& timings);

}  // namespace remesh::pipeline

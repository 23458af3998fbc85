#pragma once
/// @file evolve_metrics.h
/// The per-step fields of the mean-curvature-flow stage; the pipeline's metrics
/// (pipeline/metrics.h) carry them, so they are defined here, below the pipeline.

#include <optional>

namespace remesh::evolve {

/// Extra fields of the mean-curvature-flow stage.
struct EvolveMetrics {
  double time = 0, volume = 0, area = 0, min_edge = 0;
  std::optional<double> radius_err;  ///< with a sphere reference: max | |x| - r(t) |
};

}  // namespace remesh::evolve

#pragma once
/// @file pipeline.h
/// The job pipeline (docs/ARCHITECTURE.md §3): the only module that knows all stages. The CLI's
/// `run`, the server's workers and the tests all drive it through run_pipeline().

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh/repair.h"
#include "core/refine/high_order_mesh.h"
#include "core/mesh/tri_mesh.h"
#include "core/pipeline/metrics.h"
#include "core/pipeline/options.h"
#include "core/util/cancel.h"

namespace remesh::pipeline {

/// 6-/10-node elements of a refined (curved) mesh (defined with the refine stage).
using HighOrderMesh = refine::HighOrderMesh;

struct JobResult {
  TriMesh mesh;
  std::vector<IterationMetrics> history;  ///< every iteration, as passed to the callback
  IterationMetrics summary;
  std::vector<StageTiming> timings;
  std::optional<HighOrderMesh> refined;
  std::vector<std::string> warnings;
};

using ProgressCallback = std::function<void(const IterationMetrics&)>;

/// Runs the job's stages on `mesh`. The callback receives the metrics of the input
/// (stage "input") and of every iteration; `cancel` is polled between iterations.
/// @throws InvalidInput (bad options, bad mesh), TopologyError (non-manifold), Cancelled,
///         LimitExceeded.
JobResult run_pipeline(TriMesh mesh, const JobOptions& options,
                       const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);
/// The same, for a mesh from a decoder that repaired it when options.repair
/// (io::DecodeOptions::repair = options.repair): the repair stage reports `decode_repairs`
/// instead of making a second pass over the mesh.
JobResult run_pipeline(TriMesh mesh, const JobOptions& options, const RepairReport& decode_repairs,
                       const ProgressCallback& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace remesh::pipeline

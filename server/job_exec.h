#pragma once
/// @file job_exec.h
/// What one job does once it has a worker: decode the upload, run the pipeline, encode the
/// result (and the report). The same function runs inside a worker process (worker_main.cc)
/// and, for an in-process service, on a pool thread; either way the result bytes are those of
/// the CLI's `run` for the same input and options.

#include <cstdint>
#include <functional>
#include <string>

#include "core/io/mesh_io.h"
#include "core/pipeline/pipeline.h"
#include "core/util/cancel.h"
#include "remesh/v1/remesh.pb.h"
#include "server/job_spec.h"

namespace remesh::server {

/// What runs a job's pipeline: run_pipeline by default; tests inject slow or failing runners
/// (in-process services only).
using JobRunner = std::function<pipeline::JobResult(TriMesh, const pipeline::JobOptions&,
                                                    const pipeline::ProgressCallback&,
                                                    const CancelToken*)>;

/// A finished job, ready to stream: the events carry everything but the byte streams.
struct JobOutput {
  v1::RemeshEvent header;   ///< result_header
  v1::RemeshEvent summary;  ///< summary (queue_seconds / total_seconds left to the caller)
  std::string result;       ///< the result bytes
  std::string report;       ///< the HTML report, when the spec asked for it
};

/// The hooks of one execution.
struct JobHooks {
  /// Called once the input is decoded (the log line's vertex and face counts).
  std::function<void(int64_t vertices, int64_t faces)> decoded;
  /// Called after every pipeline iteration; may throw Cancelled.
  pipeline::ProgressCallback progress;
  JobRunner runner;  ///< empty = pipeline::run_pipeline
};

/// Decodes `input` (max_vertices, the plan's repair setting), runs the pipeline and encodes.
/// `input` is consumed (freed once decoded).
/// @throws the core's exceptions (InvalidInput, LimitExceeded, Cancelled, ...).
JobOutput execute_job(const v1::JobSpec& spec, JobPlan plan, std::string input,
                      int64_t max_vertices, const JobHooks& hooks, const CancelToken* cancel);

}  // namespace remesh::server

#pragma once
/// @file job_spec.h
/// What a JobSpec asks for, checked before any mesh byte is received, and the job's result in
/// the encoding it asked for (the same bytes as the CLI's `run`).

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/pipeline/pipeline.h"
#include "remesh/v1/remesh.pb.h"

namespace remesh::server {

struct JobPlan {
  io::MeshFormat input = io::MeshFormat::obj;
  v1::MeshFormat output = v1::MESH_FORMAT_OBJ;          ///< the proto's; GMSH/VTU are refined
  io::MeshFormat output_linear = io::MeshFormat::obj;   ///< for the linear formats
  pipeline::JobOptions options;                         ///< validated, with max_iterations
};

/// Checks the spec and fills `plan` as it goes, so that what was resolved before a refusal
/// (the output format, for the job's log line) is kept.
/// @throws InvalidInput naming the field, LimitExceeded for a mesh over max_mesh_bytes.
void plan_job(const v1::JobSpec& spec, uint64_t max_mesh_bytes, int max_iterations, JobPlan& plan);

/// The result bytes for the plan's output format (refined writers for GMSH/VTU).
std::string encode_job_result(const pipeline::JobResult& result, const JobPlan& plan,
                              const v1::JobSpec& spec);

/// Whether this build has the refined-mesh writers (.msh, .vtu).
bool have_refined_writers();

/// The input formats a job may name, by name: core's readable formats (io::readable_formats).
std::vector<std::string> input_format_names();
/// The output formats a job may ask for, by name: core's writable formats
/// (io::writable_formats), then, with the refined-mesh writers, core/refine's
/// (refine::refined_format_names).
std::vector<std::string> output_format_names();

}  // namespace remesh::server

#include "server/job_spec.h"

#include <cmath>

#include "core/util/errors.h"
#include "server/proto_convert.h"

#if __has_include("core/refine/high_order_io.h")
#include "core/refine/high_order_io.h"
#define REMESH_HAVE_REFINED_WRITERS 1
#else
#define REMESH_HAVE_REFINED_WRITERS 0
#endif

namespace remesh::server {

bool have_refined_writers() { return REMESH_HAVE_REFINED_WRITERS; }

namespace {

std::vector<std::string> names_of(const std::vector<io::MeshFormat>& formats) {
  std::vector<std::string> names;
  for (const io::MeshFormat f : formats) names.emplace_back(io::format_name(f));
  return names;
}

/// "a, b or c".
std::string listing(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
  return s;
}

}  // namespace

std::vector<std::string> input_format_names() { return names_of(io::readable_formats()); }

std::vector<std::string> output_format_names() {
  std::vector<std::string> names = names_of(io::writable_formats());
#if REMESH_HAVE_REFINED_WRITERS
  const auto& refined = refine::refined_format_names();
  names.insert(names.end(), refined.begin(), refined.end());
#endif
  return names;
}

void plan_job(const v1::JobSpec& spec, uint64_t max_mesh_bytes, int max_iterations, JobPlan& plan) {
  if (spec.total_bytes() == 0)
    throw InvalidInput("total_bytes: must be > 0 (the exact size of the mesh upload)");
  if (spec.total_bytes() > max_mesh_bytes)
    throw LimitExceeded("total_bytes: a mesh of " + std::to_string(spec.total_bytes()) +
                        " bytes exceeds the server's limit of " + std::to_string(max_mesh_bytes) +
                        " bytes");
  const auto in = convert::to_core(spec.input_format());
  if (!in)
    throw InvalidInput(std::string("input_format: ") +
                       (v1::MeshFormat_IsValid(spec.input_format())
                            ? std::string(convert::format_name(spec.input_format()))
                            : "unknown enum value " + std::to_string(spec.input_format())) +
                       " cannot be decoded (expected " + listing(input_format_names()) + ")");
  plan.input = *in;
  plan.output = spec.output_format() == v1::MESH_FORMAT_UNSPECIFIED ? spec.input_format()
                                                                     : spec.output_format();
  if (plan.output == v1::MESH_FORMAT_GMSH || plan.output == v1::MESH_FORMAT_VTU) {
    if (!have_refined_writers())
      throw InvalidInput(std::string("output_format: ") +
                         std::string(convert::format_name(plan.output)) +
                         " (refined-mesh output) is not available in this server build");
    if (spec.options().refine() == v1::REFINE_ORDER_NONE)
      throw InvalidInput(std::string("output_format: ") +
                         std::string(convert::format_name(plan.output)) +
                         " needs refine (quadratic or cubic)");
  } else {
    const auto out = convert::to_core(plan.output);
    if (!out) throw InvalidInput("output_format: unknown enum value " + std::to_string(plan.output));
    plan.output_linear = *out;
  }
  if (spec.draco_quantization_bits() < 0 || spec.draco_quantization_bits() > 30)
    throw InvalidInput("draco_quantization_bits: " + std::to_string(spec.draco_quantization_bits()) +
                       " is out of range (0 = lossless, or 1..30)");
  if (!std::isfinite(spec.time_limit_s()) || spec.time_limit_s() < 0)
    throw InvalidInput("time_limit_s: must be finite and >= 0");
  plan.options = convert::to_core(spec.options());
  plan.options.max_iterations = max_iterations;
  pipeline::validate_options(plan.options);
}

std::string encode_job_result(const pipeline::JobResult& result, const JobPlan& plan,
                              const v1::JobSpec& spec) {
  if (plan.output == v1::MESH_FORMAT_GMSH || plan.output == v1::MESH_FORMAT_VTU) {
#if REMESH_HAVE_REFINED_WRITERS
    if (!result.refined) throw SolverError("refine: the pipeline returned no refined mesh");
    return plan.output == v1::MESH_FORMAT_GMSH ? refine::msh_string(*result.refined)
                                               : refine::vtu_string(*result.refined);
#else
    throw InvalidInput("output_format: refined-mesh output is not available in this build");
#endif
  }
  io::EncodeOptions eopt;
  eopt.draco_quantization_bits = spec.draco_quantization_bits();
  eopt.glb_draco = !spec.glb_uncompressed();
  return io::encode_mesh(result.mesh, plan.output_linear, eopt);
}

}  // namespace remesh::server

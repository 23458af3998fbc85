#include "server/job_exec.h"

#include <optional>
#include <utility>

#include "core/report/report.h"
#include "server/proto_convert.h"

namespace remesh::server {

JobOutput execute_job(const v1::JobSpec& spec, JobPlan plan, std::string input,
                      int64_t max_vertices, const JobHooks& hooks, const CancelToken* cancel) {
  io::DecodeOptions dopt;
  dopt.max_vertices = max_vertices;
  dopt.repair = plan.options.repair;
  io::DecodeReport decoded;
  TriMesh mesh = io::decode_mesh(input, plan.input, dopt, &decoded);
  std::string().swap(input);
  plan.options.feature_edges.insert(plan.options.feature_edges.end(),
                                    decoded.feature_edges.begin(), decoded.feature_edges.end());
  if (hooks.decoded)
    hooks.decoded(static_cast<int64_t>(mesh.n_vertices()), static_cast<int64_t>(mesh.n_faces()));
  std::optional<TriMesh> report_input;  // the report shows the input beside the result
  if (spec.report()) report_input = mesh;

  pipeline::JobResult result =
      hooks.runner ? hooks.runner(std::move(mesh), plan.options, hooks.progress, cancel)
                   : pipeline::run_pipeline(std::move(mesh), plan.options, decoded.repair,
                                            hooks.progress, cancel);
  result.mesh.garbage_collection();
  result.warnings.insert(result.warnings.begin(), decoded.warnings.begin(), decoded.warnings.end());
  JobOutput out;
  out.result = encode_job_result(result, plan, spec);
  if (report_input) {
    report::ReportOptions ro;
    if (!spec.client_tag().empty()) ro.input_name = spec.client_tag();
    ro.output_name = "result." + std::string(convert::format_name(plan.output));
    out.report = report::report_html(*report_input, result, plan.options, ro);
  }
  auto* h = out.header.mutable_result_header();
  h->set_format(plan.output);
  h->set_total_bytes(out.result.size());
  h->set_vertices(static_cast<int64_t>(result.mesh.n_vertices()));
  h->set_faces(static_cast<int64_t>(result.mesh.n_faces()));
  auto* s = out.summary.mutable_summary();
  s->set_status("ok");
  *s->mutable_metrics() = convert::to_proto(result.summary);
  for (const auto& t : result.timings) *s->add_timings() = convert::to_proto(t);
  for (const auto& w : result.warnings) s->add_warnings(w);
  return out;
}

}  // namespace remesh::server

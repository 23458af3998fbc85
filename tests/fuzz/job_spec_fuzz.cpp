// libFuzzer target: the service's job-spec path on wire bytes. The input is parsed as a
// RemeshRequest (what the server reads) and as a RemeshEvent (what the client reads):
//  - request: a JobSpec's formats map to a core format or to "none" and always have a name;
//    convert::to_core(options) -> validate_options with the server's iteration limit, as the
//    server's handle_spec does: only InvalidInput may escape, accepted options satisfy the
//    documented ranges, and core -> proto -> core gives the same options back;
//  - event: metrics, timings and the result header convert without throwing.
// Built when the service libraries are (REMESH_BUILD_SERVICE=ON in the fuzz build).
#include <cmath>
#include <cstdio>
#include <string>

#include "server/proto_convert.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

using remesh::fuzz::die;

template <class F>
void invalid_input_only(const char* where, F&& f) {
  try {
    f();
  } catch (const remesh::InvalidInput& e) {
    if (std::string_view(e.what()).empty()) die(where, "InvalidInput with an empty message");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", where, e.what());
    die(where, "exception other than InvalidInput");
  }
}

void no_exception(const char* where, const auto& f) {
  try {
    f();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", where, e.what());
    die(where, "threw");
  }
}

bool same(const remesh::pipeline::JobOptions& a, const remesh::pipeline::JobOptions& b) {
  return a.optimize_iterations == b.optimize_iterations && a.untangle == b.untangle &&
         a.adapt == b.adapt && a.target_edge == b.target_edge &&
         a.target_edge_rel == b.target_edge_rel && a.refine == b.refine && a.degree == b.degree &&
         a.projection == b.projection && a.surface == b.surface && a.reference == b.reference &&
         a.evolve_time == b.evolve_time && a.evolve_dt == b.evolve_dt &&
         a.adapt_every == b.adapt_every;
}

void check_spec(const remesh::v1::JobSpec& spec) {
  using namespace remesh;
  for (const auto f : {spec.input_format(), spec.output_format()}) {
    (void)convert::to_core(f);
    if (convert::format_name(f).empty()) die("format_name", "empty name");
  }
  pipeline::JobOptions o;
  bool converted = false;
  invalid_input_only("to_core(JobOptions)", [&] {
    o = convert::to_core(spec.options());
    converted = true;
  });
  if (!converted) return;
  o.max_iterations = 1000;  // the server's default --max-iterations
  bool accepted = false;
  invalid_input_only("validate_options", [&] {
    pipeline::validate_options(o);
    accepted = true;
  });
  if (!accepted) return;
  if (o.degree < 1 || o.degree > 6) die("validate_options", "accepted degree outside 1..6");
  if (o.optimize_iterations < 0 || o.optimize_iterations > o.max_iterations)
    die("validate_options", "accepted an iteration count outside 0..max_iterations");
  if (!std::isfinite(o.target_edge) || o.target_edge < 0 || !std::isfinite(o.target_edge_rel) ||
      o.target_edge_rel < 0)
    die("validate_options", "accepted a non-finite or negative target edge");
  // Adapt needs a size: a target edge (absolute or relative) or a tolerance (error-driven sizing).
  if (o.adapt && o.target_edge <= 0 && o.target_edge_rel <= 0 && o.tolerance <= 0 &&
      o.tolerance_rel <= 0)
    die("validate_options", "accepted adapt without a target edge or a tolerance");
  if (!std::isfinite(o.evolve_time) || o.evolve_time < 0 || !std::isfinite(o.evolve_dt) ||
      o.evolve_dt < 0)
    die("validate_options", "accepted a non-finite or negative evolve time/step");
  if (o.adapt_every < 1) die("validate_options", "accepted adapt_every < 1");
  pipeline::JobOptions back;
  invalid_input_only("round trip", [&] { back = convert::to_core(convert::to_proto(o)); });
  back.max_iterations = o.max_iterations;
  if (!same(o, back)) die("proto_convert", "core -> proto -> core changed accepted options");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace remesh;
  if (size > 4096) return -1;
  v1::RemeshRequest req;
  if (req.ParseFromArray(data, static_cast<int>(size)) && req.has_spec()) check_spec(req.spec());
  v1::JobSpec spec;
  if (spec.ParseFromArray(data, static_cast<int>(size))) check_spec(spec);
  v1::RemeshEvent ev;
  if (ev.ParseFromArray(data, static_cast<int>(size))) {
    no_exception("to_core(IterationMetrics)", [&] {
      if (ev.has_metrics()) (void)convert::to_core(ev.metrics());
      if (ev.has_summary()) {
        (void)convert::to_core(ev.summary().metrics());
        for (const auto& t : ev.summary().timings()) (void)convert::to_core(t);
      }
      if (ev.has_result_header()) (void)convert::format_name(ev.result_header().format());
    });
  }
  return 0;
}

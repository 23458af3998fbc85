// libFuzzer target: job-spec validation. Bytes -> pipeline::JobOptions (ints, doubles with a
// bias towards hostile values, the enum/spec strings through their parsers) ->
// validate_options. Accepted options must satisfy the documented ranges; a reference spec that
// parses must give a surface whose spec() parses back and a finite bounding box.
#include <fuzzer/FuzzedDataProvider.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/pipeline/pipeline.h"
#include "core/shapes/implicit_surface.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

using remesh::fuzz::die;

double hostile_double(FuzzedDataProvider& in) {
  static constexpr double kSpecial[] = {0.0,
                                        -0.0,
                                        -1.0,
                                        1e-300,
                                        1e-9,
                                        1e9,
                                        1e300,
                                        std::numeric_limits<double>::infinity(),
                                        -std::numeric_limits<double>::infinity(),
                                        std::numeric_limits<double>::quiet_NaN(),
                                        std::numeric_limits<double>::denorm_min(),
                                        std::numeric_limits<double>::max()};
  if (in.ConsumeBool()) return in.PickValueInArray(kSpecial);
  return in.ConsumeFloatingPoint<double>();
}

int hostile_int(FuzzedDataProvider& in) {
  static constexpr int kSpecial[] = {0, -1, 1, 6, 7, 1000, 1001, std::numeric_limits<int>::min(),
                                     std::numeric_limits<int>::max()};
  if (in.ConsumeBool()) return in.PickValueInArray(kSpecial);
  return in.ConsumeIntegral<int>();
}

template <class F>
void typed_only(const char* where, F&& f) {
  try {
    f();
  } catch (const remesh::InvalidInput& e) {
    if (std::string_view(e.what()).empty()) die(where, "InvalidInput with an empty message");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: %s\n", where, e.what());
    die(where, "exception other than InvalidInput");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace remesh;
  if (size > 4096) return -1;
  FuzzedDataProvider in(data, size);
  pipeline::JobOptions o;
  o.optimize_iterations = hostile_int(in);
  o.untangle = in.ConsumeBool();
  o.adapt = in.ConsumeBool();
  o.target_edge = hostile_double(in);
  o.target_edge_rel = hostile_double(in);
  o.degree = hostile_int(in);
  o.evolve_time = hostile_double(in);
  o.evolve_dt = hostile_double(in);
  o.adapt_every = hostile_int(in);
  o.max_iterations = hostile_int(in);
  const std::string projection = in.ConsumeRandomLengthString(16);
  const std::string refine = in.ConsumeRandomLengthString(16);
  const std::string surface_name = in.ConsumeRandomLengthString(16);
  o.reference = in.ConsumeRandomLengthString(64);

  typed_only("parse_projection", [&] { o.projection = pipeline::parse_projection(projection); });
  typed_only("parse_refine", [&] { o.refine = pipeline::parse_refine(refine); });
  typed_only("parse_surface", [&] { o.surface = pipeline::parse_surface(surface_name); });
  typed_only("parse_reference", [&] {
    if (o.reference.empty()) return;
    const auto surface = shapes::parse_reference(o.reference);
    if (!surface) die("parse_reference", "returned null without throwing");
    const std::string spec = surface->spec();
    const auto again = shapes::parse_reference(spec);
    if (!again || again->spec() != spec) die("parse_reference", "spec() does not parse back");
    const auto box = surface->bounding_box();
    if (!box.min().allFinite() || !box.max().allFinite() || box.isEmpty())
      die("parse_reference", "accepted a surface with a non-finite or empty bounding box");
    // (F at the box centre is not checked: radial surfaces such as "harmonic" are singular at
    // the origin, F(0) = NaN, which is harmless.)
  });

  bool accepted = false;
  typed_only("validate_options", [&] {
    pipeline::validate_options(o);
    accepted = true;
  });
  if (!accepted) return 0;
  // Documented ranges of accepted options.
  if (o.degree < 1 || o.degree > 6) die("validate_options", "accepted degree outside 1..6");
  if (o.optimize_iterations < 0 || o.optimize_iterations > o.max_iterations)
    die("validate_options", "accepted an iteration count outside 0..max_iterations");
  if (o.max_iterations < 1) die("validate_options", "accepted max_iterations < 1");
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
  return 0;
}

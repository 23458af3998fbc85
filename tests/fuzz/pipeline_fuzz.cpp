// libFuzzer target: random small valid mesh -> one optimization iteration (through
// run_pipeline when its optimize stage is available, else optimize::optimize_iteration) ->
// invariants: still a valid 2-manifold (validate), no NaN/Inf, same vertex count, no new folds.
#include <fuzzer/FuzzedDataProvider.h>

#include <string>

#include "core/mesh/validate.h"
#include "core/ops/edge_flip.h"
#include "core/optimize/optimize.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/implicit_surface.h"
#include "tests/fuzz/fuzz_common.h"

namespace {

using remesh::fuzz::die;

/// Every non-finite point, non-manifold element or deleted element is a defect.
void check_mesh(const remesh::TriMesh& mesh, const char* when) {
  for (auto v : mesh.vertices())
    if (!mesh.point(v).allFinite()) die(when, "non-finite vertex position");
  const auto report = remesh::validate(mesh);
  if (!report.ok()) {
    std::fprintf(stderr, "%s: %s\n", when, report.summary().c_str());
    for (const auto& i : report.issues) std::fprintf(stderr, "  %s\n", i.message.c_str());
    die(when, "mesh no longer valid");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace remesh;
  if (size > 4096) return -1;
  FuzzedDataProvider in(data, size);
  // Shape: icosphere (levels 0..2) or a lat-long ellipsoid; scale 1e-3..1e3.
  const double scale = std::pow(10.0, in.ConsumeIntegralInRange<int>(-3, 3));
  std::unique_ptr<shapes::ImplicitSurface> surface;
  TriMesh mesh;
  if (in.ConsumeBool()) {
    const double r = scale;
    surface = shapes::parse_reference("sphere:r=" + std::to_string(r));
    mesh = shapes::icosphere(in.ConsumeIntegralInRange<int>(0, 2), r);
  } else {
    const double a = scale * in.ConsumeFloatingPointInRange<double>(0.5, 2.0);
    const double b = scale * in.ConsumeFloatingPointInRange<double>(0.5, 2.0);
    const double c = scale * in.ConsumeFloatingPointInRange<double>(0.5, 2.0);
    surface = shapes::parse_reference("ellipsoid:a=" + std::to_string(a) +
                                      ",b=" + std::to_string(b) + ",c=" + std::to_string(c));
    mesh = shapes::latlong_mesh(*surface, in.ConsumeIntegralInRange<int>(3, 12),
                                in.ConsumeIntegralInRange<int>(3, 16));
  }
  // Perturb along the surface (may create folds), then a few random valid flips.
  const double amp = scale * in.ConsumeFloatingPointInRange<double>(0.0, 0.3);
  shapes::perturb(mesh, *surface, amp, in.ConsumeIntegral<uint32_t>());
  for (int k = in.ConsumeIntegralInRange<int>(0, 8); k > 0; --k) {
    const int e = in.ConsumeIntegralInRange<int>(0, static_cast<int>(mesh.n_edges()) - 1);
    const EdgeHandle eh(e);
    if (ops::is_flip_valid(mesh, eh)) mesh.flip(eh);
  }
  check_mesh(mesh, "generated input");
  const int64_t folded_before = quality::count_folded(mesh);
  const size_t nv = mesh.n_vertices();
  const int degree = in.ConsumeIntegralInRange<int>(1, 6);
  const bool walf = in.ConsumeBool();

  TriMesh out;
  try {
    pipeline::JobOptions job{.optimize_iterations = 1, .degree = degree,
                             .projection = walf ? pipeline::Projection::walf
                                                : pipeline::Projection::linear};
    out = pipeline::run_pipeline(mesh, job).mesh;
  } catch (const InvalidInput& e) {
    if (std::string_view(e.what()).find("not available") == std::string_view::npos) {
      std::fprintf(stderr, "run_pipeline: %s\n", e.what());
      die("run_pipeline", "rejected a valid mesh and valid options");
    }
    // This build's pipeline has no optimize stage yet: drive the stage directly.
    optimize::OptimizeOptions opt;
    opt.fit.degree = degree;
    opt.fit.threads = 1;
    opt.step.threads = 1;
    opt.threads = 1;
    opt.reconstruction = fitting::reconstruction_factory(
        walf ? fitting::ReconstructionKind::walf : fitting::ReconstructionKind::linear, opt.fit);
    out = mesh;
    optimize::optimize_iteration(out, opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "one iteration: %s\n", e.what());
    die("one iteration", "threw on a valid mesh");
  }
  if (out.has_vertex_status() || out.has_face_status()) out.garbage_collection();
  check_mesh(out, "after one iteration");
  if (out.n_vertices() != nv) die("one iteration", "vertex count changed");
  const int64_t folded_after = quality::count_folded(out);
  if (folded_after > folded_before) {
    std::fprintf(stderr, "folded %lld -> %lld\n", static_cast<long long>(folded_before),
                 static_cast<long long>(folded_after));
    die("one iteration", "new folded triangles");
  }
  return 0;
}

#include <cmath>
#include <string>
#include <utility>

#include "core/pipeline/pipeline.h"
#include "core/shapes/implicit_surface.h"
#include "core/util/errors.h"

namespace remesh::pipeline {

Projection parse_projection(std::string_view s) {
  if (s == "walf") return Projection::walf;
  if (s == "linear") return Projection::linear;
  if (s == "walton") return Projection::walton;
  if (s == "none") return Projection::none;
  throw InvalidInput("projection: unknown value '" + std::string(s) +
                     "' (expected walf, linear, walton or none)");
}

std::string_view projection_name(Projection p) {
  switch (p) {
    case Projection::walf: return "walf";
    case Projection::linear: return "linear";
    case Projection::walton: return "walton";
    case Projection::none: return "none";
  }
  return "?";
}

ReferenceSurface parse_surface(std::string_view s) {
  if (s == "input") return ReferenceSurface::input;
  if (s == "iteration") return ReferenceSurface::iteration;
  throw InvalidInput("surface: unknown value '" + std::string(s) +
                     "' (expected input or iteration)");
}

std::string_view surface_name(ReferenceSurface s) {
  return s == ReferenceSurface::input ? "input" : "iteration";
}

RefineOrder parse_refine(std::string_view s) {
  if (s == "quadratic") return RefineOrder::quadratic;
  if (s == "cubic") return RefineOrder::cubic;
  if (s == "none" || s.empty()) return RefineOrder::none;
  throw InvalidInput("refine: unknown value '" + std::string(s) +
                     "' (expected quadratic or cubic)");
}

void validate_options(const JobOptions& o) {
  auto fail = [](const std::string& m) { throw InvalidInput(m); };
  if (o.degree < 1 || o.degree > 6)
    fail("degree: " + std::to_string(o.degree) + " is out of range (1..6)");
  if (o.optimize_iterations < 0)
    fail("optimize: iteration count " + std::to_string(o.optimize_iterations) +
         " must not be negative");
  if (o.max_iterations < 1) fail("max_iterations: must be at least 1");
  if (o.optimize_iterations > o.max_iterations)
    fail("optimize: " + std::to_string(o.optimize_iterations) + " iterations exceed the limit of " +
         std::to_string(o.max_iterations));
  if (!std::isfinite(o.target_edge) || o.target_edge < 0)
    fail("target_edge: must be a finite length >= 0");
  if (!std::isfinite(o.target_edge_rel) || o.target_edge_rel < 0)
    fail("target_edge_rel: must be a finite factor >= 0");
  if (o.target_edge > 0 && o.target_edge_rel > 0)
    fail("target_edge and target_edge_rel: give only one of them");
  if (o.target_edge_rel > 0 && (o.target_edge_rel < 1e-3 || o.target_edge_rel > 1e3))
    fail("target_edge_rel: " + std::to_string(o.target_edge_rel) + " is out of range (0.001..1000)");
  for (const auto& [name, v] : {std::pair{"tolerance", o.tolerance}, {"tolerance_rel", o.tolerance_rel},
                                 {"min_edge", o.min_edge}, {"max_edge", o.max_edge}})
    if (!std::isfinite(v) || v < 0) fail(std::string(name) + ": must be finite and >= 0");
  if (o.tolerance > 0 && o.tolerance_rel > 0)
    fail("tolerance and tolerance_rel: give only one of them");
  if (o.tolerance_rel > 0.1)
    fail("tolerance_rel: " + std::to_string(o.tolerance_rel) + " is out of range (0..0.1)");
  if (!(o.gradation > 1) || !std::isfinite(o.gradation))
    fail("gradation: " + std::to_string(o.gradation) + " must be > 1");
  if (o.min_edge > 0 && o.max_edge > 0 && o.min_edge > o.max_edge)
    fail("min_edge: " + std::to_string(o.min_edge) + " exceeds max_edge " + std::to_string(o.max_edge));
  const bool sizing = o.tolerance > 0 || o.tolerance_rel > 0;
  if (sizing && (o.target_edge > 0 || o.target_edge_rel > 0))
    fail("tolerance: give a tolerance or a target edge (target_edge, target_edge_rel), not both");
  if (sizing && o.evolve_time > 0)
    fail("tolerance: error-driven sizing is not available with evolve (the surface moves)");
  if (o.adapt && !sizing && o.target_edge == 0 && o.target_edge_rel == 0)
    fail("adapt: needs target_edge, target_edge_rel or a tolerance");
  if (!std::isfinite(o.evolve_time) || o.evolve_time < 0)
    fail("evolve: end time must be finite and >= 0");
  if (!std::isfinite(o.evolve_dt) || o.evolve_dt < 0) fail("dt: must be finite and >= 0");
  if (o.adapt_every < 1) fail("adapt_every: must be at least 1");
  if (!std::isfinite(o.feature_angle_deg) || o.feature_angle_deg < 0 || o.feature_angle_deg > 180)
    fail("feature_angle: " + std::to_string(o.feature_angle_deg) +
         " is out of range (0..180 degrees; 0 = no detected creases)");
  for (const auto& [a, b] : o.feature_edges)
    if (a < 0 || b < 0 || a == b)
      fail("feature_edges: (" + std::to_string(a) + ", " + std::to_string(b) +
           ") is not a pair of two vertex indices");
  if (!o.reference.empty()) (void)shapes::parse_reference(o.reference);  // names the bad part
}

}  // namespace remesh::pipeline

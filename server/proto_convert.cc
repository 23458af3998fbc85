#include "server/proto_convert.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "core/util/errors.h"

namespace remesh::convert {
namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

}  // namespace

pipeline::JobOptions to_core(const v1::JobOptions& p) {
  pipeline::JobOptions o;
  o.optimize_iterations = p.optimize_iterations();
  o.untangle = p.untangle();
  o.adapt = p.adapt();
  o.target_edge = p.target_edge();
  o.target_edge_rel = p.target_edge_rel();
  switch (p.refine()) {
    case v1::REFINE_ORDER_NONE: o.refine = pipeline::RefineOrder::none; break;
    case v1::REFINE_ORDER_QUADRATIC: o.refine = pipeline::RefineOrder::quadratic; break;
    case v1::REFINE_ORDER_CUBIC: o.refine = pipeline::RefineOrder::cubic; break;
    default: throw InvalidInput("refine: unknown enum value " + std::to_string(p.refine()));
  }
  if (p.degree() != 0) o.degree = p.degree();
  switch (p.projection()) {
    case v1::PROJECTION_UNSPECIFIED:
    case v1::PROJECTION_WALF: o.projection = pipeline::Projection::walf; break;
    case v1::PROJECTION_LINEAR: o.projection = pipeline::Projection::linear; break;
    case v1::PROJECTION_WALTON: o.projection = pipeline::Projection::walton; break;
    case v1::PROJECTION_NONE: o.projection = pipeline::Projection::none; break;
    default: throw InvalidInput("projection: unknown enum value " + std::to_string(p.projection()));
  }
  switch (p.surface()) {
    case v1::REFERENCE_SURFACE_UNSPECIFIED:
    case v1::REFERENCE_SURFACE_INPUT: o.surface = pipeline::ReferenceSurface::input; break;
    case v1::REFERENCE_SURFACE_ITERATION: o.surface = pipeline::ReferenceSurface::iteration; break;
    default: throw InvalidInput("surface: unknown enum value " + std::to_string(p.surface()));
  }
  switch (p.repair()) {
    case v1::REPAIR_MODE_UNSPECIFIED:
    case v1::REPAIR_MODE_ON: o.repair = true; break;
    case v1::REPAIR_MODE_OFF: o.repair = false; break;
    default: throw InvalidInput("repair: unknown enum value " + std::to_string(p.repair()));
  }
  if (p.has_feature_angle_deg()) o.feature_angle_deg = p.feature_angle_deg();
  o.tolerance = p.tolerance();
  o.tolerance_rel = p.tolerance_rel();
  o.min_edge = p.min_edge();
  o.max_edge = p.max_edge();
  if (p.gradation() != 0) o.gradation = p.gradation();
  if (p.feature_edges_size() % 2 != 0)
    throw InvalidInput("feature_edges: " + std::to_string(p.feature_edges_size()) +
                       " indices is not a list of pairs");
  for (int i = 0; i + 1 < p.feature_edges_size(); i += 2)
    o.feature_edges.emplace_back(p.feature_edges(i), p.feature_edges(i + 1));
  o.reference = p.reference();
  o.evolve_time = p.evolve_time();
  o.evolve_dt = p.evolve_dt();
  if (p.adapt_every() != 0) o.adapt_every = p.adapt_every();
  return o;
}

v1::JobOptions to_proto(const pipeline::JobOptions& o) {
  v1::JobOptions p;
  p.set_optimize_iterations(o.optimize_iterations);
  p.set_untangle(o.untangle);
  p.set_adapt(o.adapt);
  p.set_target_edge(o.target_edge);
  p.set_target_edge_rel(o.target_edge_rel);
  switch (o.refine) {
    case pipeline::RefineOrder::none: p.set_refine(v1::REFINE_ORDER_NONE); break;
    case pipeline::RefineOrder::quadratic: p.set_refine(v1::REFINE_ORDER_QUADRATIC); break;
    case pipeline::RefineOrder::cubic: p.set_refine(v1::REFINE_ORDER_CUBIC); break;
  }
  p.set_degree(o.degree);
  switch (o.projection) {
    case pipeline::Projection::walf: p.set_projection(v1::PROJECTION_WALF); break;
    case pipeline::Projection::linear: p.set_projection(v1::PROJECTION_LINEAR); break;
    case pipeline::Projection::walton: p.set_projection(v1::PROJECTION_WALTON); break;
    case pipeline::Projection::none: p.set_projection(v1::PROJECTION_NONE); break;
  }
  p.set_surface(o.surface == pipeline::ReferenceSurface::input
                    ? v1::REFERENCE_SURFACE_INPUT
                    : v1::REFERENCE_SURFACE_ITERATION);
  p.set_repair(o.repair ? v1::REPAIR_MODE_ON : v1::REPAIR_MODE_OFF);
  p.set_feature_angle_deg(o.feature_angle_deg);
  p.set_tolerance(o.tolerance);
  p.set_tolerance_rel(o.tolerance_rel);
  p.set_min_edge(o.min_edge);
  p.set_max_edge(o.max_edge);
  p.set_gradation(o.gradation);
  for (const auto& [a, b] : o.feature_edges) {
    p.add_feature_edges(a);
    p.add_feature_edges(b);
  }
  p.set_reference(o.reference);
  p.set_evolve_time(o.evolve_time);
  p.set_evolve_dt(o.evolve_dt);
  p.set_adapt_every(o.adapt_every);
  return p;
}

v1::IterationMetrics to_proto(const pipeline::IterationMetrics& m) {
  v1::IterationMetrics p;
  p.set_stage(m.stage);
  p.set_iteration(m.iteration);
  p.set_vertices(m.vertices);
  p.set_faces(m.faces);
  p.set_min_angle_deg(m.min_angle_deg);
  p.set_max_angle_deg(m.max_angle_deg);
  p.set_valence_min(m.valence_min);
  p.set_valence_max(m.valence_max);
  p.set_folded(m.folded);
  p.set_energy(m.energy);
  p.set_max_displacement(m.max_displacement);
  p.set_dist_to_input_max(m.dist_to_input_max);
  p.set_dist_to_input_rms(m.dist_to_input_rms);
  p.set_elapsed_s(m.elapsed_s);
  p.set_repaired(m.repaired);
  p.set_feature_edges(m.feature_edges);
  if (m.faceted_dist_max) p.set_faceted_dist_max(*m.faceted_dist_max);
  if (m.self_intersections) p.set_self_intersections(*m.self_intersections);
  if (m.ref) {
    auto* r = p.mutable_ref();
    r->set_ref_dist_max(m.ref->ref_dist_max);
    r->set_ref_dist_rms(m.ref->ref_dist_rms);
    r->set_ref_normal_err_max(m.ref->ref_normal_err_max);
    r->set_ref_mean_curv_err_max(m.ref->ref_mean_curv_err_max);
    r->set_ref_gauss_curv_err_max(m.ref->ref_gauss_curv_err_max);
    if (m.ref->ref_feature_dist_max) r->set_ref_feature_dist_max(*m.ref->ref_feature_dist_max);
    r->set_ref_faceted_dist_max(m.ref->ref_faceted_dist_max);
  }
  if (m.evolve) {
    auto* e = p.mutable_evolve();
    e->set_time(m.evolve->time);
    e->set_volume(m.evolve->volume);
    e->set_area(m.evolve->area);
    e->set_min_edge(m.evolve->min_edge);
    if (m.evolve->radius_err) e->set_radius_err(*m.evolve->radius_err);
  }
  return p;
}

pipeline::IterationMetrics to_core(const v1::IterationMetrics& p) {
  pipeline::IterationMetrics m;
  m.stage = p.stage();
  m.iteration = p.iteration();
  m.vertices = p.vertices();
  m.faces = p.faces();
  m.min_angle_deg = p.min_angle_deg();
  m.max_angle_deg = p.max_angle_deg();
  m.valence_min = p.valence_min();
  m.valence_max = p.valence_max();
  m.folded = p.folded();
  m.energy = p.energy();
  m.max_displacement = p.max_displacement();
  m.dist_to_input_max = p.dist_to_input_max();
  m.dist_to_input_rms = p.dist_to_input_rms();
  m.elapsed_s = p.elapsed_s();
  m.repaired = p.repaired();
  m.feature_edges = p.feature_edges();
  if (p.has_faceted_dist_max()) m.faceted_dist_max = p.faceted_dist_max();
  if (p.has_self_intersections()) m.self_intersections = p.self_intersections();
  if (p.has_ref()) {
    const auto& r = p.ref();
    m.ref = pipeline::ReferenceMetrics{.ref_dist_max = r.ref_dist_max(),
                                       .ref_dist_rms = r.ref_dist_rms(),
                                       .ref_normal_err_max = r.ref_normal_err_max(),
                                       .ref_mean_curv_err_max = r.ref_mean_curv_err_max(),
                                       .ref_gauss_curv_err_max = r.ref_gauss_curv_err_max()};
    if (r.has_ref_feature_dist_max()) m.ref->ref_feature_dist_max = r.ref_feature_dist_max();
    m.ref->ref_faceted_dist_max = r.ref_faceted_dist_max();
  }
  if (p.has_evolve()) {
    const auto& e = p.evolve();
    pipeline::EvolveMetrics em;
    em.time = e.time();
    em.volume = e.volume();
    em.area = e.area();
    em.min_edge = e.min_edge();
    if (e.has_radius_err()) em.radius_err = e.radius_err();
    m.evolve = em;
  }
  return m;
}

v1::StageTiming to_proto(const pipeline::StageTiming& t) {
  v1::StageTiming p;
  p.set_stage(t.stage);
  p.set_seconds(t.seconds);
  p.set_iterations(t.iterations);
  return p;
}

pipeline::StageTiming to_core(const v1::StageTiming& p) {
  return {.stage = p.stage(), .seconds = p.seconds(), .iterations = p.iterations()};
}

std::optional<io::MeshFormat> to_core(v1::MeshFormat f) {
  switch (f) {
    case v1::MESH_FORMAT_OBJ: return io::MeshFormat::obj;
    case v1::MESH_FORMAT_DRACO: return io::MeshFormat::draco;
    case v1::MESH_FORMAT_PLY: return io::MeshFormat::ply;
    case v1::MESH_FORMAT_OFF: return io::MeshFormat::off;
    case v1::MESH_FORMAT_STL: return io::MeshFormat::stl;
    case v1::MESH_FORMAT_GLB: return io::MeshFormat::glb;
    default: return std::nullopt;
  }
}

v1::MeshFormat to_proto(io::MeshFormat f) {
  switch (f) {
    case io::MeshFormat::obj: return v1::MESH_FORMAT_OBJ;
    case io::MeshFormat::draco: return v1::MESH_FORMAT_DRACO;
    case io::MeshFormat::ply: return v1::MESH_FORMAT_PLY;
    case io::MeshFormat::off: return v1::MESH_FORMAT_OFF;
    case io::MeshFormat::stl: return v1::MESH_FORMAT_STL;
    case io::MeshFormat::glb: return v1::MESH_FORMAT_GLB;
  }
  return v1::MESH_FORMAT_UNSPECIFIED;
}

v1::MeshFormat format_from_path(std::string_view path) {
  const auto dot = path.rfind('.');
  const std::string ext = dot == std::string_view::npos ? "" : lower(path.substr(dot));
  if (ext == ".obj") return v1::MESH_FORMAT_OBJ;
  if (ext == ".drc") return v1::MESH_FORMAT_DRACO;
  if (ext == ".ply") return v1::MESH_FORMAT_PLY;
  if (ext == ".off") return v1::MESH_FORMAT_OFF;
  if (ext == ".stl") return v1::MESH_FORMAT_STL;
  if (ext == ".glb") return v1::MESH_FORMAT_GLB;
  if (ext == ".msh") return v1::MESH_FORMAT_GMSH;
  if (ext == ".vtu") return v1::MESH_FORMAT_VTU;
  throw InvalidInput(std::string(path) +
                     ": unknown mesh format extension (expected .obj .drc .ply .off .stl .glb, "
                     "or .msh .vtu for refined output)");
}

std::string_view format_name(v1::MeshFormat f) {
  switch (f) {
    case v1::MESH_FORMAT_OBJ: return "obj";
    case v1::MESH_FORMAT_DRACO: return "draco";
    case v1::MESH_FORMAT_PLY: return "ply";
    case v1::MESH_FORMAT_OFF: return "off";
    case v1::MESH_FORMAT_STL: return "stl";
    case v1::MESH_FORMAT_GLB: return "glb";
    case v1::MESH_FORMAT_GMSH: return "msh";
    case v1::MESH_FORMAT_VTU: return "vtu";
    default: return "unspecified";
  }
}

}  // namespace remesh::convert

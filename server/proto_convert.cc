#include "server/proto_convert.h"

#include <algorithm>
#include <cctype>
#include <string>

#include "core/util/errors.h"
#include "google/protobuf/descriptor.h"
#include "google/protobuf/reflection.h"

namespace remesh::convert {
namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

}  // namespace

namespace {

namespace pb = google::protobuf;

/// The enum type's value prefix by the proto style rule: "RefineOrder" -> "REFINE_ORDER_".
std::string enum_prefix(const pb::EnumDescriptor& e) {
  std::string r;
  for (const char c : e.name()) {
    if (std::isupper(static_cast<unsigned char>(c)) && !r.empty()) r += '_';
    r += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  }
  return r + "_";
}

/// The field of v1::JobOptions that carries `spec` (same name). A table row without its field
/// is a build that does not match its proto: the tests check there is none.
const pb::FieldDescriptor& field_of(const pipeline::OptionSpec& spec) {
  const auto* f = v1::JobOptions::descriptor()->FindFieldByName(std::string(spec.name));
  if (!f) throw SolverError("job option " + std::string(spec.name) + " has no proto field");
  return *f;
}

/// The option's value on the wire; nullopt when the field is unset (no presence: 0/empty is
/// its value; enums: 0 is the default; proto3 optional: not present).
std::optional<pipeline::OptionValue> wire_value(const v1::JobOptions& p,
                                                const pipeline::OptionSpec& spec) {
  const auto& f = field_of(spec);
  const auto* r = p.GetReflection();
  if (f.is_repeated()) {
    const int n = r->FieldSize(p, &f);
    if (n % 2 != 0)
      throw InvalidInput(std::string(spec.name) + ": " + std::to_string(n) +
                         " indices is not a list of pairs");
    pipeline::IndexPairs pairs;
    for (int i = 0; i + 1 < n; i += 2)
      pairs.emplace_back(r->GetRepeatedInt32(p, &f, i), r->GetRepeatedInt32(p, &f, i + 1));
    return pairs;
  }
  if (f.has_presence() && !r->HasField(p, &f)) return std::nullopt;
  switch (f.cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_BOOL: return r->GetBool(p, &f);
    case pb::FieldDescriptor::CPPTYPE_INT32: return static_cast<long long>(r->GetInt32(p, &f));
    case pb::FieldDescriptor::CPPTYPE_INT64: return static_cast<long long>(r->GetInt64(p, &f));
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: return r->GetDouble(p, &f);
    case pb::FieldDescriptor::CPPTYPE_FLOAT: return static_cast<double>(r->GetFloat(p, &f));
    case pb::FieldDescriptor::CPPTYPE_STRING: return r->GetString(p, &f);
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      const int v = r->GetEnumValue(p, &f);
      if (v == 0) return std::nullopt;  // UNSPECIFIED (or the enum's default, e.g. NONE)
      const auto* ev = f.enum_type()->FindValueByNumber(v);
      const std::string prefix = enum_prefix(*f.enum_type());
      if (!ev || ev->name().rfind(prefix, 0) != 0)
        throw InvalidInput(std::string(spec.name) + ": unknown enum value " + std::to_string(v));
      return lower(ev->name().substr(prefix.size()));
    }
    default: break;
  }
  throw SolverError("job option " + std::string(spec.name) + ": unsupported proto field type");
}

void set_wire_value(v1::JobOptions& p, const pipeline::OptionSpec& spec,
                    const pipeline::OptionValue& v) {
  const auto& f = field_of(spec);
  const auto* r = p.GetReflection();
  if (const auto* pairs = std::get_if<pipeline::IndexPairs>(&v)) {
    for (const auto& [a, b] : *pairs) {
      r->AddInt32(&p, &f, a);
      r->AddInt32(&p, &f, b);
    }
    return;
  }
  switch (f.cpp_type()) {
    case pb::FieldDescriptor::CPPTYPE_BOOL: return r->SetBool(&p, &f, std::get<bool>(v));
    case pb::FieldDescriptor::CPPTYPE_INT32:
      return r->SetInt32(&p, &f, static_cast<int32_t>(std::get<long long>(v)));
    case pb::FieldDescriptor::CPPTYPE_INT64: return r->SetInt64(&p, &f, std::get<long long>(v));
    case pb::FieldDescriptor::CPPTYPE_DOUBLE: return r->SetDouble(&p, &f, std::get<double>(v));
    case pb::FieldDescriptor::CPPTYPE_FLOAT:
      return r->SetFloat(&p, &f, static_cast<float>(std::get<double>(v)));
    case pb::FieldDescriptor::CPPTYPE_STRING:
      return r->SetString(&p, &f, std::get<std::string>(v));
    case pb::FieldDescriptor::CPPTYPE_ENUM: {
      std::string name = enum_prefix(*f.enum_type()) + std::get<std::string>(v);
      std::transform(name.begin(), name.end(), name.begin(),
                     [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
      const auto* ev = f.enum_type()->FindValueByName(name);
      if (!ev) throw SolverError("job option " + std::string(spec.name) + ": no enum value " + name);
      return r->SetEnumValue(&p, &f, ev->number());
    }
    default: break;
  }
  throw SolverError("job option " + std::string(spec.name) + ": unsupported proto field type");
}

}  // namespace

pipeline::JobOptions to_core(const v1::JobOptions& p) {
  pipeline::JobOptions o;
  for (const auto& spec : pipeline::job_option_table())
    if (const auto v = wire_value(p, spec)) pipeline::set_option(o, spec, *v);
  return o;
}

v1::JobOptions to_proto(const pipeline::JobOptions& o) {
  v1::JobOptions p;
  for (const auto& spec : pipeline::job_option_table())
    set_wire_value(p, spec, pipeline::get_option(o, spec));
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

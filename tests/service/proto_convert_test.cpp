#include "server/proto_convert.h"

#include <gtest/gtest.h>

#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/util/errors.h"

namespace remesh {
namespace {

TEST(ProtoConvert, JobOptionsRoundTrip) {
  pipeline::JobOptions o;
  o.optimize_iterations = 7;
  o.untangle = true;
  o.adapt = true;
  o.target_edge_rel = 0.5;
  o.refine = pipeline::RefineOrder::cubic;
  o.degree = 4;
  o.projection = pipeline::Projection::walton;
  o.surface = pipeline::ReferenceSurface::iteration;
  o.reference = "torus:R=1,r=0.3";
  o.evolve_time = 0.1;
  o.evolve_dt = 1e-3;
  o.adapt_every = 3;
  const auto back = convert::to_core(convert::to_proto(o));
  EXPECT_EQ(back.optimize_iterations, 7);
  EXPECT_TRUE(back.untangle);
  EXPECT_TRUE(back.adapt);
  EXPECT_EQ(back.target_edge_rel, 0.5);
  EXPECT_EQ(back.refine, pipeline::RefineOrder::cubic);
  EXPECT_EQ(back.degree, 4);
  EXPECT_EQ(back.projection, pipeline::Projection::walton);
  EXPECT_EQ(back.surface, pipeline::ReferenceSurface::iteration);
  EXPECT_EQ(back.reference, "torus:R=1,r=0.3");
  EXPECT_EQ(back.evolve_time, 0.1);
  EXPECT_EQ(back.evolve_dt, 1e-3);
  EXPECT_EQ(back.adapt_every, 3);
}

TEST(ProtoConvert, UnsetFieldsTakeCoreDefaults) {
  const auto o = convert::to_core(v1::JobOptions{});
  const pipeline::JobOptions d;
  EXPECT_EQ(o.degree, d.degree);
  EXPECT_EQ(o.adapt_every, d.adapt_every);
  EXPECT_EQ(o.projection, pipeline::Projection::walf);
  EXPECT_EQ(o.surface, pipeline::ReferenceSurface::input);
  EXPECT_EQ(o.refine, pipeline::RefineOrder::none);
}

// The table of job options (core/pipeline/options.h) and the proto's JobOptions name the same
// options: a field without a row, or a row without a field, fails here.
TEST(ProtoConvert, EveryProtoFieldIsAJobOptionAndBack) {
  const auto* d = v1::JobOptions::descriptor();
  std::set<std::string> fields;
  for (int i = 0; i < d->field_count(); ++i) fields.insert(d->field(i)->name());
  std::set<std::string> rows;
  for (const auto& s : pipeline::job_option_table()) rows.insert(std::string(s.name));
  EXPECT_EQ(fields, rows);
  // Options whose default is not 0 must be proto3 optional (or an enum whose 0 is the
  // default), so that "unset" differs from 0 on the wire.
  const pipeline::JobOptions defaults;
  for (const auto& s : pipeline::job_option_table()) {
    const auto* f = d->FindFieldByName(std::string(s.name));
    ASSERT_NE(f, nullptr) << s.name;
    const auto v = pipeline::get_option(defaults, s);
    const bool zero_default =
        (std::holds_alternative<long long>(v) && std::get<long long>(v) == 0) ||
        (std::holds_alternative<double>(v) && std::get<double>(v) == 0) ||
        (std::holds_alternative<bool>(v) && !std::get<bool>(v)) ||
        (std::holds_alternative<std::string>(v) && s.type == pipeline::OptionType::text &&
         std::get<std::string>(v).empty()) ||
        std::holds_alternative<pipeline::IndexPairs>(v) ||
        s.type == pipeline::OptionType::choice;
    if (!zero_default) {
      EXPECT_TRUE(f->has_presence()) << s.name << " needs `optional`";
    }
  }
}

TEST(ProtoConvert, EveryOptionCrossesTheWireAndUnsetIsTheDefault) {
  const pipeline::JobOptions defaults;
  const auto unset = convert::to_core(v1::JobOptions{});
  for (const auto& s : pipeline::job_option_table()) {
    EXPECT_EQ(pipeline::get_option(unset, s), pipeline::get_option(defaults, s)) << s.name;
    // A value that is not the default: the option's largest, or the last choice, ...
    pipeline::JobOptions o;
    pipeline::OptionValue v;
    switch (s.type) {
      case pipeline::OptionType::boolean: v = true; break;
      case pipeline::OptionType::integer: v = static_cast<long long>(s.max ? *s.max : 4); break;
      case pipeline::OptionType::real: v = s.max ? *s.max : 1.25; break;
      case pipeline::OptionType::text: v = std::string("sphere:r=2"); break;
      case pipeline::OptionType::choice: v = std::string(s.choices.back()); break;
      case pipeline::OptionType::pairs: v = pipeline::IndexPairs{{3, 4}}; break;
    }
    pipeline::set_option(o, s, v);
    const auto back = convert::to_core(convert::to_proto(o));
    EXPECT_EQ(pipeline::get_option(back, s), v) << s.name;
  }
}

TEST(ProtoConvert, OutOfRangeOnTheWireIsRefusedNamingTheOption) {
  for (const auto& [name, set] :
       std::vector<std::pair<std::string, void (*)(v1::JobOptions&)>>{
           {"degree", [](v1::JobOptions& p) { p.set_degree(0); }},
           {"gradation", [](v1::JobOptions& p) { p.set_gradation(1); }},
           {"adapt_every", [](v1::JobOptions& p) { p.set_adapt_every(0); }},
           {"feature_angle_deg", [](v1::JobOptions& p) { p.set_feature_angle_deg(181); }},
           {"optimize_iterations", [](v1::JobOptions& p) { p.set_optimize_iterations(-1); }},
           {"feature_edges", [](v1::JobOptions& p) { p.add_feature_edges(1); }}}) {
    v1::JobOptions p;
    set(p);
    try {
      convert::to_core(p);
      ADD_FAILURE() << name << ": accepted";
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
  }
}

TEST(ProtoConvert, UnknownEnumIsInvalidInputNamingTheField) {
  v1::JobOptions p;
  p.set_projection(static_cast<v1::Projection>(42));
  try {
    convert::to_core(p);
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("projection"), std::string::npos);
  }
}

TEST(ProtoConvert, MetricsRoundTripWithOptionalGroups) {
  pipeline::IterationMetrics m;
  m.stage = "optimize";
  m.iteration = 3;
  m.vertices = 1562;
  m.faces = 3120;
  m.min_angle_deg = 31.5;
  m.max_angle_deg = 101.25;
  m.valence_min = 4;
  m.valence_max = 8;
  m.folded = 2;
  m.energy = 1.5;
  m.max_displacement = 1e-3;
  m.dist_to_input_max = 2e-5;
  m.dist_to_input_rms = 1e-5;
  m.elapsed_s = 0.25;
  m.ref = pipeline::ReferenceMetrics{1e-4, 5e-5, 1e-3, 1e-2, 1e-1};
  pipeline::EvolveMetrics ev;
  ev.time = 0.01;
  ev.volume = 4.1;
  ev.area = 12.5;
  ev.min_edge = 0.05;
  ev.radius_err = 1e-6;
  m.evolve = ev;
  m.self_intersections = 7;
  const auto back = convert::to_core(convert::to_proto(m));
  EXPECT_EQ(pipeline::to_json(back), pipeline::to_json(m));
  EXPECT_EQ(back.self_intersections, std::optional<int64_t>(7));

  // A measured 0 stays measured (proto3 optional keeps its presence), distinct from unset.
  m.self_intersections = 0;
  const auto zero = convert::to_proto(m);
  EXPECT_TRUE(zero.has_self_intersections());
  EXPECT_EQ(convert::to_core(zero).self_intersections, std::optional<int64_t>(0));
  EXPECT_NE(pipeline::to_json(convert::to_core(zero)).find("\"self_intersections\":0"), std::string::npos);

  pipeline::IterationMetrics plain;
  plain.stage = "input";
  EXPECT_FALSE(convert::to_proto(plain).has_self_intersections());
  const auto p2 = convert::to_core(convert::to_proto(plain));
  EXPECT_FALSE(p2.ref.has_value());
  EXPECT_FALSE(p2.evolve.has_value());
  EXPECT_FALSE(p2.self_intersections.has_value());
  EXPECT_EQ(pipeline::to_json(p2), pipeline::to_json(plain));
}

TEST(ProtoConvert, FormatsByExtension) {
  EXPECT_EQ(convert::format_from_path("a/b.OBJ"), v1::MESH_FORMAT_OBJ);
  EXPECT_EQ(convert::format_from_path("x.drc"), v1::MESH_FORMAT_DRACO);
  EXPECT_EQ(convert::format_from_path("x.msh"), v1::MESH_FORMAT_GMSH);
  EXPECT_THROW(convert::format_from_path("x.txt"), InvalidInput);
  for (auto f : {io::MeshFormat::obj, io::MeshFormat::draco, io::MeshFormat::ply,
                 io::MeshFormat::off, io::MeshFormat::stl})
    EXPECT_EQ(convert::to_core(convert::to_proto(f)), f);
  EXPECT_FALSE(convert::to_core(v1::MESH_FORMAT_GMSH).has_value());
}

}  // namespace
}  // namespace remesh

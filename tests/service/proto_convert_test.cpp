#include "server/proto_convert.h"

#include <gtest/gtest.h>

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

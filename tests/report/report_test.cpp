// The HTML report's data: the display mesh (full, and decimated past max_faces with the worst
// angle kept visible), and report_html's filled template. Rendering in a browser is
// tests/report/check_report.py's job (report_render_test).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/features/features.h"
#include "core/pipeline/pipeline.h"
#include "core/quality/quality.h"
#include "core/report/report.h"
#include "core/shapes/feature_shapes.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace remesh::report {
namespace {

TEST(DisplayMesh, SmallMeshIsShownWhole) {
  const TriMesh m = shapes::icosphere(3);
  const shapes::Sphere sphere(1.0);
  const DisplayMesh d = display_mesh(m, &sphere, 5000);
  EXPECT_FALSE(d.decimated);
  EXPECT_EQ(d.source_faces, m.n_faces());
  EXPECT_EQ(d.positions.size(), 3 * m.n_vertices());
  EXPECT_EQ(d.indices.size(), 3 * m.n_faces());
  ASSERT_EQ(d.face_min_angle.size(), m.n_faces());
  ASSERT_EQ(d.face_error.size(), m.n_faces());
  const double worst = *std::min_element(d.face_min_angle.begin(), d.face_min_angle.end());
  EXPECT_NEAR(worst, quality::quality_report(m).min_angle_deg, 1e-3);
  // Vertices lie on the sphere: the error is the centroid's chord error, h^2-small.
  const double e = *std::max_element(d.face_error.begin(), d.face_error.end());
  EXPECT_GT(e, 1e-4);
  EXPECT_LT(e, 2e-2);
}

TEST(DisplayMesh, LargeMeshIsDecimatedAndKeepsItsWorstAngleVisible) {
  TriMesh m = shapes::latlong_mesh(shapes::Sphere(1.0), 200, 400);  // ~160k faces, slivers at poles
  const double worst = quality::quality_report(m).min_angle_deg;
  ASSERT_GT(m.n_faces(), 150000u);
  const DisplayMesh d = display_mesh(m, nullptr, 20000);
  EXPECT_TRUE(d.decimated);
  EXPECT_EQ(d.source_faces, m.n_faces());
  const size_t shown = d.indices.size() / 3;
  EXPECT_LE(shown, 20000u);
  EXPECT_GT(shown, 5000u);  // not decimated to nothing
  EXPECT_EQ(d.face_min_angle.size(), shown);
  for (uint32_t i : d.indices) ASSERT_LT(i, d.positions.size() / 3);
  // Colours are the worst angle near each displayed face: the pole's slivers still show.
  EXPECT_NEAR(*std::min_element(d.face_min_angle.begin(), d.face_min_angle.end()), worst, 1e-3);
  // The displayed vertices stay near the sphere (cluster means of points on it).
  for (size_t i = 0; i < d.positions.size(); i += 3) {
    const double r = std::hypot(d.positions[i], d.positions[i + 1], d.positions[i + 2]);
    ASSERT_NEAR(r, 1.0, 0.05);
  }
}

TEST(DisplayMesh, FeatureEdgesAreTheCreases) {
  TriMesh m = shapes::capped_cylinder_mesh(shapes::CappedCylinder(1.0, 1.0), 2 * M_PI / 24, 0.5, 1);
  m.request_edge_status();
  m.request_vertex_status();
  m.request_face_status();
  features::mark_features(m, {});
  const int64_t creases = features::count_feature_edges(m);
  ASSERT_GE(creases, 40);  // two circles of about 24 edges
  const DisplayMesh d = display_mesh(m, nullptr, 100000);
  ASSERT_EQ(d.feature_edges.size(), 2 * static_cast<size_t>(creases));
  for (size_t i = 0; i < d.feature_edges.size(); i += 2) {  // each pair on a crease circle
    const float* a = &d.positions[3 * d.feature_edges[i]];
    const float* b = &d.positions[3 * d.feature_edges[i + 1]];
    EXPECT_NEAR(std::hypot(a[0], a[1]), 1.0, 1e-5);
    EXPECT_NEAR(std::hypot(b[0], b[1]), 1.0, 1e-5);
    EXPECT_NEAR(a[2], b[2], 1e-5);
  }
}

TEST(ReportHtml, FillsTheTemplateWithTheJob) {
  const TriMesh input = shapes::latlong_mesh(shapes::Sphere(1.0), 12, 24);
  pipeline::JobOptions o;
  o.optimize_iterations = 2;
  o.reference = "sphere:r=1";
  pipeline::JobResult r = pipeline::run_pipeline(input, o);
  r.mesh.garbage_collection();
  r.warnings.push_back("a warning with </script> inside");
  const std::string html = report_html(input, r, o, {.input_name = "in<put>.obj"});
  for (const char* marker : {"/*@THREE_JS@*/", "/*@ORBIT_JS@*/", "/*@REPORT_DATA@*/"})
    EXPECT_EQ(html.find(marker), std::string::npos) << marker;
  EXPECT_NE(html.find("THREE"), std::string::npos);
  EXPECT_NE(html.find("OrbitControls"), std::string::npos);
  const size_t data = html.find("id=\"report-data\"");
  ASSERT_NE(data, std::string::npos);
  const size_t end = html.find("</script>", data);
  const std::string json = html.substr(data, end - data);
  // Nothing in the data can close its script element early.
  EXPECT_NE(json.find("\\u003c/script>"), std::string::npos);
  EXPECT_NE(json.find("\"title\":\"in\\u003cput>.obj\""), std::string::npos);
  EXPECT_NE(json.find("\"reference\":\"sphere:r=1\""), std::string::npos);
  EXPECT_NE(json.find("\"face_error\""), std::string::npos);
  EXPECT_NE(json.find("\"ref_dist_max\""), std::string::npos);
  // One record per iteration plus the summary.
  size_t records = 0;
  for (size_t at = json.find("\"stage\":"); at != std::string::npos; at = json.find("\"stage\":", at + 1))
    ++records;
  EXPECT_GE(records, r.history.size() + 1);
  // Self-intersections: in the input record and the summary only, and a row of the
  // input/output quality table.
  size_t self_int = 0;
  for (size_t at = json.find("\"self_intersections\":"); at != std::string::npos;
       at = json.find("\"self_intersections\":", at + 1))
    ++self_int;
  EXPECT_EQ(self_int, 2u);
  EXPECT_NE(json.find("\"self_intersections\":0,"), std::string::npos);  // a sphere has none
  EXPECT_NE(html.find("['self_intersections', 'self-intersections"), std::string::npos);
}

}  // namespace
}  // namespace remesh::report

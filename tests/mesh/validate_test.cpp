// Mesh validation: one case per problem kind (kind and named element), summary counts,
// issue cap, require_valid's exception types.

#include "core/mesh/validate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "core/util/errors.h"

namespace remesh {
namespace {

using Faces = std::vector<std::array<int, 3>>;
using ::testing::HasSubstr;

// Outward tetrahedron on vertices base..base+3.
std::vector<Vec3> tet_points(const Vec3& shift = Vec3::Zero()) {
  return {shift + Vec3(0, 0, 0), shift + Vec3(1, 0, 0), shift + Vec3(0, 1, 0),
          shift + Vec3(0, 0, 1)};
}
Faces tet_faces(int b = 0) {
  return {{b, b + 2, b + 1}, {b, b + 1, b + 3}, {b, b + 3, b + 2}, {b + 1, b + 2, b + 3}};
}

// The only issue of the report, checked for kind and element.
void expect_single(const ValidationReport& r, IssueKind kind, int element, int other = -1) {
  ASSERT_EQ(r.n_issues, 1u) << r.summary();
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].kind, kind) << r.issues[0].message;
  EXPECT_EQ(r.issues[0].element, element) << r.issues[0].message;
  if (other != -1) {
    EXPECT_EQ(r.issues[0].other, other) << r.issues[0].message;
  }
  EXPECT_EQ(r.count(kind), 1u);
}

TEST(ValidateSoup, CleanClosedTetrahedron) {
  const auto r = validate_soup(tet_points(), tet_faces());
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.n_issues, 0u);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.n_vertices, 4);
  EXPECT_EQ(r.n_faces, 4);
  EXPECT_EQ(r.n_edges, 6);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.n_components, 1);
  EXPECT_EQ(r.n_boundary_loops, 0);
  EXPECT_THAT(r.summary(), HasSubstr("closed"));
  EXPECT_NO_THROW(require_valid(tet_points(), tet_faces()));
}

TEST(ValidateSoup, SummaryCountsComponentsLoopsAndEuler) {
  // Two tetrahedra: 2 components, chi 4.
  auto pts = tet_points();
  for (const auto& p : tet_points(Vec3(5, 0, 0))) pts.push_back(p);
  auto faces = tet_faces();
  for (const auto& f : tet_faces(4)) faces.push_back(f);
  auto r = validate_soup(pts, faces);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.n_components, 2);
  EXPECT_EQ(r.euler_characteristic, 4);
  // Open annulus (a triangulated band around a square): 2 boundary loops, chi 0.
  std::vector<Vec3> band;
  Faces bf;
  for (int j = 0; j < 4; ++j) {
    const double a = j * M_PI / 2;
    band.emplace_back(std::cos(a), std::sin(a), 0);
    band.emplace_back(std::cos(a), std::sin(a), 1);
  }
  for (int j = 0; j < 4; ++j) {
    const int b0 = 2 * j, t0 = 2 * j + 1, b1 = 2 * ((j + 1) % 4), t1 = b1 + 1;
    bf.push_back({b0, b1, t1});
    bf.push_back({b0, t1, t0});
  }
  r = validate_soup(band, bf);
  EXPECT_TRUE(r.ok()) << r.summary();
  EXPECT_EQ(r.n_boundary_loops, 2);
  EXPECT_EQ(r.n_boundary_edges, 8);
  EXPECT_EQ(r.euler_characteristic, 0);
  EXPECT_FALSE(r.closed);
  // One triangle: 1 loop, chi 1.
  r = validate_soup({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {{0, 1, 2}});
  EXPECT_EQ(r.n_boundary_loops, 1);
  EXPECT_EQ(r.euler_characteristic, 1);
  EXPECT_EQ(r.n_components, 1);
}

TEST(ValidateSoup, NonFiniteCoordinate) {
  auto pts = tet_points();
  pts[2][1] = std::numeric_limits<double>::quiet_NaN();
  const auto r = validate_soup(pts, tet_faces());
  expect_single(r, IssueKind::kNonFiniteCoordinate, 2);
  EXPECT_THAT(r.issues[0].message, HasSubstr("vertex 2"));
  EXPECT_FALSE(r.ok());
}

TEST(ValidateSoup, IndexOutOfRange) {
  auto faces = tet_faces();
  faces[1] = {0, 7, 3};
  faces[3] = {-1, 2, 3};
  const auto r = validate_soup(tet_points(), faces);
  EXPECT_EQ(r.count(IssueKind::kIndexOutOfRange), 2u);
  ASSERT_GE(r.issues.size(), 2u);
  EXPECT_EQ(r.issues[0].kind, IssueKind::kIndexOutOfRange);
  EXPECT_EQ(r.issues[0].element, 1);
  EXPECT_EQ(r.issues[0].other, 7);
  EXPECT_THAT(r.issues[0].message, HasSubstr("face 1"));
  EXPECT_EQ(r.issues[1].element, 3);
  EXPECT_EQ(r.issues[1].other, -1);
  EXPECT_EQ(r.n_faces, 2);  // the bad faces are left out of the topology
}

TEST(ValidateSoup, DegenerateFaceRepeatedIndex) {
  auto pts = tet_points();
  auto faces = tet_faces();
  faces.push_back({1, 1, 2});
  const auto r = validate_soup(pts, faces);
  expect_single(r, IssueKind::kDegenerateFace, 4);
  EXPECT_THAT(r.issues[0].message, HasSubstr("repeated vertex index 1"));
}

TEST(ValidateSoup, DegenerateFaceZeroArea) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}};
  const auto r = validate_soup(pts, {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}});
  ASSERT_GE(r.issues.size(), 1u);
  EXPECT_EQ(r.count(IssueKind::kDegenerateFace), 1u);
  EXPECT_EQ(r.issues[0].kind, IssueKind::kDegenerateFace);
  EXPECT_EQ(r.issues[0].element, 2);
  EXPECT_THAT(r.issues[0].message, HasSubstr("zero area"));
  // Tiny but well-shaped faces are not degenerate.
  const std::vector<Vec3> tiny = {{0, 0, 0}, {1e-12, 0, 0}, {0, 1e-12, 0}};
  EXPECT_TRUE(validate_soup(tiny, {{0, 1, 2}}).ok());
}

TEST(ValidateSoup, DuplicateFace) {
  auto faces = tet_faces();
  faces.push_back({2, 1, 0});  // same set as face 0 (and same orientation)
  const auto r = validate_soup(tet_points(), faces);
  expect_single(r, IssueKind::kDuplicateFace, 4, 0);
  EXPECT_THAT(r.issues[0].message, HasSubstr("same vertices as face 0"));
  EXPECT_TRUE(r.closed);  // the duplicate is left out of the topology
}

TEST(ValidateSoup, NonManifoldEdge) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  const auto r = validate_soup(pts, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}});
  ASSERT_EQ(r.count(IssueKind::kNonManifoldEdge), 1u) << r.summary();
  EXPECT_EQ(r.n_errors, 1u) << r.summary();
  EXPECT_EQ(r.issues[0].kind, IssueKind::kNonManifoldEdge);
  EXPECT_EQ(r.issues[0].element, 0);
  EXPECT_EQ(r.issues[0].other, 1);
  EXPECT_THAT(r.issues[0].message, HasSubstr("edge (0, 1) is shared by 3 faces (0, 1, 2)"));
}

TEST(ValidateSoup, NonManifoldVertex) {
  // Two tetrahedra sharing vertex 0 only.
  auto pts = tet_points();
  for (const auto& p : tet_points(Vec3(-1, -1, -1))) pts.push_back(p);
  pts[4] = pts[0];
  auto faces = tet_faces();
  for (auto f : tet_faces(4)) {
    for (int& i : f) i = i == 4 ? 0 : i;
    faces.push_back(f);
  }
  pts.pop_back();
  pts.push_back(Vec3(-1, -1, 0));
  const auto r = validate_soup(pts, faces);
  // Vertex 4 is no longer used: an isolated-vertex warning besides the error.
  EXPECT_EQ(r.n_errors, 1u) << r.summary();
  EXPECT_EQ(r.count(IssueKind::kNonManifoldVertex), 1u);
  EXPECT_EQ(r.issues[0].kind, IssueKind::kNonManifoldVertex);
  EXPECT_EQ(r.issues[0].element, 0);
  EXPECT_THAT(r.issues[0].message, HasSubstr("2 separate fans"));
  EXPECT_EQ(r.n_components, 1);
}

TEST(ValidateSoup, InconsistentOrientation) {
  const std::vector<Vec3> pts = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  const auto r = validate_soup(pts, {{0, 1, 2}, {2, 0, 3}});
  expect_single(r, IssueKind::kInconsistentOrientation, 0, 1);
  EXPECT_THAT(r.issues[0].message, HasSubstr("faces 0 and 1 traverse edge (2, 0)"));
  // A tetrahedron with one face flipped: each of its three edges is reported.
  auto faces = tet_faces();
  std::swap(faces[3][1], faces[3][2]);
  const auto t = validate_soup(tet_points(), faces);
  EXPECT_EQ(t.count(IssueKind::kInconsistentOrientation), 3u);
  for (const auto& i : t.issues) EXPECT_EQ(i.other, 3);
}

TEST(ValidateSoup, IsolatedVertexIsAWarning) {
  auto pts = tet_points();
  pts.emplace_back(3, 3, 3);
  const auto r = validate_soup(pts, tet_faces());
  expect_single(r, IssueKind::kIsolatedVertex, 4);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.n_warnings, 1u);
  EXPECT_EQ(r.euler_characteristic, 2);  // isolated vertices do not count
  EXPECT_NO_THROW(require_valid(r));
}

TEST(ValidateSoup, StoredIssuesAreCappedButAllCounted) {
  auto pts = tet_points();
  for (int i = 0; i < 300; ++i) pts.emplace_back(i, 5, 5);
  auto r = validate_soup(pts, tet_faces());
  EXPECT_EQ(r.issues.size(), 100u);
  EXPECT_EQ(r.n_issues, 300u);
  EXPECT_EQ(r.count(IssueKind::kIsolatedVertex), 300u);
  r = validate_soup(pts, tet_faces(), {.max_issues = 5});
  EXPECT_EQ(r.issues.size(), 5u);
}

TEST(RequireValid, ThrowsTypedErrorsWithTheFirstMessageAndTheTotal) {
  auto pts = tet_points();
  pts[1][0] = std::numeric_limits<double>::infinity();
  pts[3][0] = std::numeric_limits<double>::infinity();
  try {
    require_valid(pts, tet_faces());
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_THAT(e.what(), HasSubstr("vertex 1: non-finite coordinate"));
    EXPECT_THAT(e.what(), HasSubstr("2 issues in total"));
  }
  const std::vector<Vec3> p2 = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  EXPECT_THROW(require_valid(p2, {{0, 1, 2}, {2, 0, 3}}), TopologyError);
  const std::vector<Vec3> p3 = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}};
  EXPECT_THROW(require_valid(p3, {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}}), TopologyError);
  EXPECT_THROW(require_valid(p3, {{0, 1, 9}}), InvalidInput);
}

TEST(ValidateMesh, CleanAndSummary) {
  const TriMesh m = mesh_from_arrays(tet_points(), tet_faces());
  const auto r = validate(m);
  EXPECT_TRUE(r.ok());
  EXPECT_EQ(r.n_issues, 0u);
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.euler_characteristic, 2);
  EXPECT_EQ(r.n_components, 1);
  EXPECT_EQ(r.n_boundary_loops, 0);
  EXPECT_NO_THROW(require_valid(m));
  // Open: a tetrahedron without one face has one boundary loop; two copies, 2 components.
  auto pts = tet_points();
  for (const auto& p : tet_points(Vec3(5, 0, 0))) pts.push_back(p);
  Faces faces = tet_faces();
  faces.pop_back();
  for (const auto& f : tet_faces(4)) faces.push_back(f);
  const auto o = validate(mesh_from_arrays(pts, faces));
  EXPECT_TRUE(o.ok());
  EXPECT_FALSE(o.closed);
  EXPECT_EQ(o.n_boundary_loops, 1);
  EXPECT_EQ(o.n_boundary_edges, 3);
  EXPECT_EQ(o.n_components, 2);
  EXPECT_EQ(o.euler_characteristic, 3);
}

TEST(ValidateMesh, ProblemsNameTheElement) {
  TriMesh m = mesh_from_arrays(tet_points(), tet_faces());
  m.set_point(VertexHandle(3), Vec3(0, 0, std::nan("")));
  auto r = validate(m);
  EXPECT_EQ(r.count(IssueKind::kNonFiniteCoordinate), 1u);
  EXPECT_EQ(r.issues[0].element, 3);
  EXPECT_THROW(require_valid(m), InvalidInput);

  TriMesh iso = mesh_from_arrays(tet_points(), tet_faces());
  iso.add_vertex(Vec3(4, 4, 4));
  r = validate(iso);
  expect_single(r, IssueKind::kIsolatedVertex, 4);
  EXPECT_TRUE(r.ok());

  const TriMesh flat = mesh_from_arrays({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}},
                                        {{0, 1, 3}, {1, 2, 3}, {0, 2, 1}});
  r = validate(flat);
  EXPECT_EQ(r.count(IssueKind::kDegenerateFace), 1u);
  EXPECT_EQ(r.issues[0].element, 2);

  // Bowtie (two triangles sharing only vertex 0): OpenMesh accepts it as a complex vertex.
  const TriMesh bow = mesh_from_arrays({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}},
                                       {{0, 1, 2}, {0, 3, 4}});
  r = validate(bow);
  expect_single(r, IssueKind::kNonManifoldVertex, 0);
  EXPECT_THROW(require_valid(bow), TopologyError);
  EXPECT_EQ(validate_soup({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}},
                          {{0, 1, 2}, {0, 3, 4}})
                .count(IssueKind::kNonManifoldVertex),
            1u);
}

}  // namespace
}  // namespace remesh

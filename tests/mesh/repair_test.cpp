// Repair of real-file defects (core/mesh/repair.h): one synthetic case per defect, each
// checked for what the report counts and for the invariants every repair must keep: the
// result validates without errors, and every input face of non-zero area survives with its
// positions (so the repaired mesh covers the input: no part lost).

#include "core/mesh/repair.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <random>
#include <set>
#include <string>

#include "core/mesh/validate.h"

namespace remesh {
namespace {

using Faces = std::vector<std::array<int, 3>>;
using Points = std::vector<Vec3>;

// Outward tetrahedron on vertices b..b+3 of tet_points(shift).
Points tet_points(const Vec3& shift = Vec3::Zero()) {
  return {shift + Vec3(0, 0, 0), shift + Vec3(1, 0, 0), shift + Vec3(0, 1, 0),
          shift + Vec3(0, 0, 1)};
}
Faces tet_faces(int b = 0) {
  return {{b, b + 2, b + 1}, {b, b + 1, b + 3}, {b, b + 3, b + 2}, {b + 1, b + 2, b + 3}};
}

// An outward unit cube: 8 vertices, 12 triangles.
void cube(Points& p, Faces& f, const Vec3& shift = Vec3::Zero()) {
  const int b = static_cast<int>(p.size());
  for (int i = 0; i < 8; ++i) p.push_back(shift + Vec3(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& s : q) {
    f.push_back({b + s[0], b + s[1], b + s[2]});
    f.push_back({b + s[0], b + s[2], b + s[3]});
  }
}

double signed_volume(const Points& p, const Faces& f) {
  double v = 0;
  for (const auto& t : f) v += p[t[0]].dot(p[t[1]].cross(p[t[2]])) / 6;
  return v;
}

// Each face as its sorted corner positions: the geometric content, independent of indices.
std::multiset<std::array<double, 9>> geometric_faces(const Points& p, const Faces& f) {
  std::multiset<std::array<double, 9>> out;
  for (const auto& t : f) {
    std::array<Vec3, 3> c{p[t[0]], p[t[1]], p[t[2]]};
    std::sort(c.begin(), c.end(), [](const Vec3& a, const Vec3& b) {
      return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
    });
    std::array<double, 9> key{};
    for (int i = 0; i < 3; ++i)
      for (int k = 0; k < 3; ++k) key[3 * i + k] = c[i][k];
    out.insert(key);
  }
  return out;
}

struct Repaired {
  Points points;
  Faces faces;
  RepairReport report;
  TriMesh mesh;
};

// Repairs, builds, and checks the invariants: no validation error, the input's distinct
// non-degenerate faces all present (as positions), nothing else added.
Repaired repair_and_check(Points p, Faces f, size_t expected_faces) {
  const auto before = geometric_faces(p, f);
  Repaired r{p, f, {}, {}};
  r.report = repair_soup(r.points, r.faces);
  EXPECT_EQ(r.faces.size(), expected_faces);
  const auto after = geometric_faces(r.points, r.faces);
  std::set<std::array<double, 9>> distinct(before.begin(), before.end());
  for (const auto& k : distinct) {
    const Vec3 a(k[0], k[1], k[2]), b(k[3], k[4], k[5]), c(k[6], k[7], k[8]);
    if ((b - a).cross(c - a).squaredNorm() == 0) continue;  // degenerate: removed
    EXPECT_EQ(after.count(k), 1u) << "an input face was lost";
  }
  r.mesh = mesh_from_repaired_soup(r.points, r.faces, r.report);
  EXPECT_EQ(r.report.faces_detached, 0);
  const ValidationReport v = validate(r.mesh);
  EXPECT_TRUE(v.ok()) << v.summary() << (v.issues.empty() ? "" : ": " + v.issues[0].message);
  EXPECT_TRUE(validate_soup(r.points, r.faces).ok());
  return r;
}

TEST(Repair, CleanMeshIsUntouched) {
  Points p;
  Faces f;
  cube(p, f);
  const Points p0 = p;
  const Faces f0 = f;
  const RepairReport r = repair_soup(p, f);
  EXPECT_EQ(r.actions(), 0);
  EXPECT_TRUE(r.describe().empty());
  EXPECT_EQ(p, p0);
  EXPECT_EQ(f, f0);
  TriMesh m = mesh_from_arrays(p, f);
  EXPECT_EQ(repair_mesh(m).actions(), 0);
  EXPECT_EQ(m.n_faces(), 12u);
}

TEST(Repair, BowtieVertexIsSplitIntoOneVertexPerFan) {
  // Two triangles touching at vertex 0 only.
  Points p{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  Faces f{{0, 1, 2}, {0, 3, 4}};
  EXPECT_EQ(validate_soup(p, f).count(IssueKind::kNonManifoldVertex), 1u);
  const Repaired r = repair_and_check(p, f, 2);
  EXPECT_EQ(r.report.pinched_vertices_split, 1);
  EXPECT_EQ(r.report.vertices_added, 1);
  EXPECT_EQ(r.points.size(), 6u);
  EXPECT_THAT(r.report.describe(), ::testing::Contains(::testing::HasSubstr("pinched vertices")));
}

TEST(Repair, ThreeFacesOnOneEdgeAreCutIntoManifoldSheets) {
  // A fin: a closed tetrahedron with an extra triangle on its edge (0, 1).
  Points p = tet_points();
  p.push_back(Vec3(0.5, -1, -1));
  Faces f = tet_faces();
  f.push_back({0, 1, 4});
  EXPECT_EQ(validate_soup(p, f).count(IssueKind::kNonManifoldEdge), 1u);
  const Repaired r = repair_and_check(p, f, 5);
  EXPECT_EQ(r.report.non_manifold_edges_split, 1);
  // The tetrahedron stays closed (it pairs across its solid wedge); the fin is its own sheet.
  const ValidationReport v = validate(r.mesh);
  EXPECT_EQ(v.n_components, 2);
  EXPECT_EQ(v.n_boundary_edges, 3);
  EXPECT_GT(r.report.vertices_added, 0);
}

TEST(Repair, TwoCubesSharingAnEdgeBecomeTwoClosedCubes) {
  Points p;
  Faces f;
  cube(p, f);
  cube(p, f, Vec3(1, 1, 0));  // shares the edge x = y = 1, z in [0, 1]
  // Same positions, separate indices: welding joins them and makes the edge non-manifold.
  const Repaired r = repair_and_check(p, f, 24);
  EXPECT_EQ(r.report.vertices_welded, 2);
  EXPECT_EQ(r.report.non_manifold_edges_split, 1);
  const ValidationReport v = validate(r.mesh);
  EXPECT_EQ(v.n_components, 2);
  EXPECT_TRUE(v.closed);
  EXPECT_NEAR(signed_volume(r.points, r.faces), 2.0, 1e-12);
}

TEST(Repair, FlippedPatchIsReorientedAndClosedSurfacesFaceOutward) {
  Points p;
  Faces f;
  cube(p, f);
  std::swap(f[0][1], f[0][2]);  // one flipped face (an orientation clash on three edges)
  std::swap(f[1][1], f[1][2]);  // and its neighbour: a flipped patch of two
  EXPECT_GT(validate_soup(p, f).count(IssueKind::kInconsistentOrientation), 0u);
  Repaired r = repair_and_check(p, f, 12);
  EXPECT_EQ(r.report.faces_reoriented, 2);  // the minority flips back
  EXPECT_NEAR(signed_volume(r.points, r.faces), 1.0, 1e-12);

  // A cube given entirely inside out: consistent, but enclosing negative volume.
  Points q;
  Faces g;
  cube(q, g);
  for (auto& t : g) std::swap(t[1], t[2]);
  r = repair_and_check(q, g, 12);
  EXPECT_EQ(r.report.components_turned_outward, 1);
  EXPECT_EQ(r.report.faces_reoriented, 12);
  EXPECT_NEAR(signed_volume(r.points, r.faces), 1.0, 1e-12);
}

TEST(Repair, OpenSurfacesKeepTheirMajorityOrientation) {
  // A 2x1 strip with the second triangle flipped: the one face is reversed, not the rest.
  Points p{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 1, 0}};
  Faces f{{0, 1, 4}, {0, 3, 4}, {1, 2, 5}, {1, 5, 4}};
  const Repaired r = repair_and_check(p, f, 4);
  EXPECT_EQ(r.report.faces_reoriented, 1);
  EXPECT_EQ(r.faces[0], (std::array<int, 3>{0, 1, 4}));
}

TEST(Repair, DuplicatedAndZeroAreaFacesAreRemoved) {
  Points p = tet_points();
  p.push_back(Vec3(0.5, 0, 0));  // 4: on edge (0, 1)
  Faces f = tet_faces();
  f.push_back(f[1]);                        // exact duplicate
  f.push_back({f[2][1], f[2][2], f[2][0]});  // the same face, rotated
  f.push_back({0, 4, 1});                   // zero area (collinear)
  f.push_back({2, 2, 3});                   // repeated index
  const Repaired r = repair_and_check(p, f, 4);
  EXPECT_EQ(r.report.duplicate_faces_removed, 2);
  EXPECT_EQ(r.report.degenerate_faces_removed, 2);
  EXPECT_EQ(r.report.unreferenced_vertices_removed, 1);  // vertex 4 only had the sliver
  EXPECT_TRUE(validate(r.mesh).closed);
}

TEST(Repair, UnweldedSoupIsWelded) {
  // STL-style: every triangle with its own three corners.
  Points p;
  Faces f;
  cube(p, f);
  Points soup;
  Faces sf;
  for (const auto& t : f) {
    const int b = static_cast<int>(soup.size());
    for (int i : t) soup.push_back(p[i]);
    sf.push_back({b, b + 1, b + 2});
  }
  const Repaired r = repair_and_check(soup, sf, 12);
  EXPECT_EQ(r.report.vertices_welded, 36 - 8);
  EXPECT_EQ(r.points.size(), 8u);
  EXPECT_TRUE(validate(r.mesh).closed);
}

TEST(Repair, NonOrientableStripIsCutOnce) {
  // A Moebius strip of 6 triangles: no orientation fits, one edge is cut.
  Points p;
  const int n = 3;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    const Vec3 c(std::cos(a), std::sin(a), 0), r(std::cos(a), std::sin(a), 0);
    const Vec3 w = std::cos(a / 2) * r + std::sin(a / 2) * Vec3(0, 0, 1);
    p.push_back(c + 0.3 * w);
    p.push_back(c - 0.3 * w);
  }
  Faces f;
  for (int i = 0; i < n; ++i) {
    const int a = 2 * i, b = 2 * i + 1;
    int c = 2 * ((i + 1) % n), d = c + 1;
    if (i == n - 1) std::swap(c, d);  // the half twist
    f.push_back({a, b, d});
    f.push_back({a, d, c});
  }
  const Repaired r = repair_and_check(p, f, 6);
  EXPECT_EQ(r.report.non_orientable_cuts, 1);
}

TEST(Repair, RepairMeshSplitsPinchedVerticesOpenMeshHolds) {
  // Two triangles touching at one vertex, plus an unreferenced vertex: OpenMesh holds it (a
  // vertex with two boundary fans), the stages cannot use it.
  TriMesh m;
  for (const Vec3& q : Points{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}, {5, 5, 5}})
    m.add_vertex(q);
  m.add_face(VertexHandle(0), VertexHandle(1), VertexHandle(2));
  m.add_face(VertexHandle(0), VertexHandle(3), VertexHandle(4));
  ASSERT_EQ(m.n_faces(), 2u);
  ASSERT_GT(validate(m).count(IssueKind::kNonManifoldVertex), 0u);
  const RepairReport r = repair_mesh(m);
  EXPECT_EQ(r.pinched_vertices_split, 1);
  EXPECT_EQ(r.unreferenced_vertices_removed, 1);
  EXPECT_TRUE(validate(m).ok()) << validate(m).summary();
  EXPECT_EQ(m.n_vertices(), 6u);
  EXPECT_EQ(m.n_faces(), 2u);
}

// A 4 x 2 strip of unit squares in z = 0 (vertex 5 j + i at (i, j, 0), counter-clockwise seen
// from +z) and a flap of two triangles hanging from its middle edge (6, 7) above (side > 0) or
// below it: that edge has three faces and both its ends are interior vertices of the strip, so
// the strip's two faces on it also meet around both ends.
void strip_with_flap(Points& p, Faces& f, double side, bool reversed, bool flap_first) {
  p.clear();
  f.clear();
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 5; ++i) p.push_back(Vec3(i, j, 0));
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 4; ++i) {
      const int a = 5 * j + i;
      f.push_back({a, a + 1, a + 6});
      f.push_back({a, a + 6, a + 5});
    }
  p.push_back(Vec3(1.5, 1.3, 0.8 * side));  // 15
  p.push_back(Vec3(2.2, 1.5, 1.0 * side));  // 16
  const Faces flap = reversed ? Faces{{7, 6, 15}, {7, 15, 16}} : Faces{{6, 7, 15}, {7, 16, 15}};
  f.insert(flap_first ? f.begin() : f.end(), flap.begin(), flap.end());
}

TEST(Repair, FlapOnAnEdgeOfAnOpenSheetIsSplitOffAtBothEnds) {
  // Pairing by the wedges around the edge pairs the flap with one strip face when the flap
  // lies on the strip's back (side < 0); the other strip face, still in the fans of both ends,
  // then shared the split edge with that pair, and building the mesh had to detach a face,
  // which left pinched vertices behind (refused by the pipeline). Now the strip pairs with
  // itself and the flap gets its own copies of vertices 6 and 7.
  for (double side : {1.0, -1.0})
    for (bool reversed : {false, true})
      for (bool flap_first : {false, true}) {
        SCOPED_TRACE("side " + std::to_string(side) + (reversed ? " reversed" : "") +
                     (flap_first ? " flap first" : ""));
        Points p;
        Faces f;
        strip_with_flap(p, f, side, reversed, flap_first);
        ASSERT_EQ(validate_soup(p, f).count(IssueKind::kNonManifoldEdge), 1u);
        const Repaired r = repair_and_check(p, f, 18);
        EXPECT_EQ(r.report.non_manifold_edges_split, 1);
        EXPECT_EQ(r.report.pinched_vertices_split, 2);  // 6 and 7: the strip's fan, the flap's
        EXPECT_EQ(r.report.vertices_added, 2);
        EXPECT_EQ(r.points.size(), 19u);
        const ValidationReport v = validate(r.mesh);
        EXPECT_EQ(v.n_components, 2);  // the strip (a disk) and the flap (a disk)
        EXPECT_EQ(v.n_boundary_loops, 2);
        EXPECT_EQ(v.euler_characteristic, 2);
        // The strip stays whole: its 16 faces still form one fan around each interior vertex.
        const size_t first_strip_face = flap_first ? 2 : 0;
        for (const int ring : {6, 7, 8}) {
          std::set<int> copies;
          for (size_t t = first_strip_face; t < first_strip_face + 16; ++t)
            for (size_t k = 0; k < 3; ++k)
              if (f[t][k] == ring) copies.insert(r.faces[t][k]);
          EXPECT_EQ(copies.size(), 1u) << "strip vertex " << ring << " was split";
        }
      }
}

TEST(Repair, FinInsideAClosedSurfaceLeavesItClosed) {
  // A cube with a fin on its edge (0, 1) that points into the solid: the cube's faces on the
  // edge pair again, the fin is split off.
  Points p;
  Faces f;
  cube(p, f);
  p.push_back(Vec3(0.5, 0.4, 0.3));
  f.push_back({0, 1, 8});
  ASSERT_EQ(validate_soup(p, f).count(IssueKind::kNonManifoldEdge), 1u);
  const Repaired r = repair_and_check(p, f, 13);
  EXPECT_EQ(r.report.pinched_vertices_split, 2);
  EXPECT_EQ(r.report.vertices_added, 2);
  const ValidationReport v = validate(r.mesh);
  EXPECT_EQ(v.n_components, 2);
  EXPECT_EQ(v.n_boundary_edges, 3);  // only the fin's
  Faces cube_faces(r.faces.begin(), r.faces.begin() + 12);
  EXPECT_NEAR(signed_volume(r.points, cube_faces), 1.0, 1e-12);
}

// Faces in a shuffled order with rotated corners (so that the fans of a vertex come in no
// particular order); rng() % n only, so the sequence is the same with every standard library.
Faces shuffled(Faces f, std::mt19937& rng) {
  for (size_t i = f.size(); i > 1; --i) std::swap(f[i - 1], f[rng() % i]);
  for (auto& t : f) std::rotate(t.begin(), t.begin() + rng() % 3, t.end());
  return f;
}

// An n x n grid of unit squares at `origin` spanned by u and w (vertex b + (n + 1) j + i).
void grid(Points& p, Faces& f, const Vec3& origin, const Vec3& u, const Vec3& w, int n) {
  const int b = static_cast<int>(p.size());
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.push_back(origin + i * u + j * w);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = b + (n + 1) * j + i;
      f.push_back({a, a + 1, a + n + 2});
      f.push_back({a, a + n + 2, a + n + 1});
    }
}

void replace_vertex(Faces& f, int from, int to) {
  for (auto& t : f)
    for (int& i : t)
      if (i == from) i = to;
}

TEST(Repair, PinchedVerticesAreSplitIntoOneVertexPerFanInAnyFaceOrder) {
  struct Case {
    std::string name;
    Points p;
    Faces f;
    int64_t pinched, added;
  };
  std::vector<Case> cases;
  {  // two closed tetrahedra sharing one apex (two closed fans)
    Case c{"two_tetrahedra_one_apex", tet_points(), tet_faces(), 1, 1};
    for (const Vec3& q : tet_points(Vec3(-1, -1, -1))) c.p.push_back(q);
    Faces g = tet_faces(4);
    replace_vertex(g, 7, 0);  // the second tetrahedron's (0, 0, 1) corner is the first's origin
    c.f.insert(c.f.end(), g.begin(), g.end());
    cases.push_back(c);
  }
  {  // a bow-tie of two open sheets touching at a corner (two boundary fans)
    Case c{"bowtie_of_open_sheets", {}, {}, 1, 1};
    grid(c.p, c.f, Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 2);
    const int b = static_cast<int>(c.p.size());
    grid(c.p, c.f, Vec3(2, 2, 0.5), Vec3(1, 0, 0), Vec3(0, 1, 0), 2);
    replace_vertex(c.f, b, 8);  // its first corner on the first sheet's last one
    cases.push_back(c);
  }
  {  // a sheet touching another with its corner at an interior vertex (a disk and a half-disk)
    Case c{"sheet_corner_on_a_sheet", {}, {}, 1, 1};
    grid(c.p, c.f, Vec3(-2, -2, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 4);
    const int b = static_cast<int>(c.p.size());
    grid(c.p, c.f, Vec3(0, 0, 0), Vec3(0.7, 0.7, 0.5), Vec3(-0.5, 0.5, 1), 2);
    replace_vertex(c.f, b, 12);  // on the centre of the first grid
    cases.push_back(c);
  }
  {  // two open sheets crossing at one interior vertex, sharing nothing else (two disks)
    Case c{"sheets_crossing_at_a_vertex", {}, {}, 1, 1};
    grid(c.p, c.f, Vec3(-2, -2, 0), Vec3(1, 0, 0), Vec3(0, 1, 0), 4);
    const int b = static_cast<int>(c.p.size());
    grid(c.p, c.f, Vec3(-1, 0.5, -1), Vec3(1, 0, 0), Vec3(0.1, -0.2, 0.5), 2);
    replace_vertex(c.f, b + 4, 12);  // its centre on the first one's
    cases.push_back(c);
  }
  {  // the flap of FlapOnAnEdgeOfAnOpenSheetIsSplitOffAtBothEnds: a pinch through an edge
    Case c{"flap_on_an_open_sheet", {}, {}, 2, 2};
    strip_with_flap(c.p, c.f, -1, false, false);
    cases.push_back(c);
  }
  std::mt19937 rng(7);
  for (const Case& c : cases)
    for (int order = 0; order < 24; ++order) {
      SCOPED_TRACE(c.name + ", order " + std::to_string(order));
      const Faces f = order == 0 ? c.f : shuffled(c.f, rng);
      ASSERT_GT(validate_soup(c.p, f).count(IssueKind::kNonManifoldVertex) +
                    validate_soup(c.p, f).count(IssueKind::kNonManifoldEdge),
                0u);
      const Repaired r = repair_and_check(c.p, f, f.size());
      EXPECT_EQ(r.report.pinched_vertices_split, c.pinched);
      EXPECT_EQ(r.report.vertices_added, c.added);
      EXPECT_EQ(r.report.vertices_welded, 0);
    }
}

TEST(Repair, RandomlyGluedFansAlwaysBecomeAManifold) {
  // Disks, half-disks, cones and closed cones glued at random vertices (pinches, non-manifold
  // edges, flaps), faces shuffled: every face is kept and nothing has to be detached.
  std::mt19937 rng(11);
  for (int it = 0; it < 400; ++it) {
    SCOPED_TRACE("iteration " + std::to_string(it));
    Points p;
    Faces f;
    const int pieces = 2 + static_cast<int>(rng() % 3);
    for (int k = 0; k < pieces; ++k) {
      const int n = 3 + static_cast<int>(rng() % 5), kind = static_cast<int>(rng() % 3);
      const bool closed = kind != 2;  // 2: a half-disk (its centre on the boundary)
      const Vec3 c(3.0 * k, 0.3 * k, 0.1 * k);
      const double z = (k % 2 ? -1.0 : 1.0) * (0.5 + 0.25 * k);
      const int b = static_cast<int>(p.size());
      p.push_back(c);
      const int rim = closed ? n : n + 1;
      for (int i = 0; i < rim; ++i) {
        const double a = (closed ? 2 * M_PI : M_PI) * i / n;
        p.push_back(c + Vec3(std::cos(a), std::sin(a), z));
      }
      for (int i = 0; i < n; ++i) f.push_back({b, b + 1 + i, b + 1 + (i + 1) % rim});
      if (kind == 0) {  // a closed cone: the base too
        const int centre = static_cast<int>(p.size());
        p.push_back(c + Vec3(0, 0, z));
        for (int i = 0; i < n; ++i) f.push_back({centre, b + 1 + (i + 1) % rim, b + 1 + i});
      }
    }
    for (int g = 0, n_glue = 1 + static_cast<int>(rng() % 4); g < n_glue; ++g) {
      const int a = static_cast<int>(rng() % p.size()), t = static_cast<int>(rng() % p.size());
      if (a != t) replace_vertex(f, a, t);
    }
    Faces kept;
    for (const auto& t : f)
      if (t[0] != t[1] && t[1] != t[2] && t[0] != t[2]) kept.push_back(t);
    f = shuffled(kept, rng);
    Points q = p;
    Faces g = f;
    RepairReport r = repair_soup(q, g);
    ASSERT_EQ(g.size() + static_cast<size_t>(r.duplicate_faces_removed + r.degenerate_faces_removed),
              f.size());
    const TriMesh m = mesh_from_repaired_soup(q, g, r);
    EXPECT_EQ(r.faces_detached, 0);
    // What the pipeline refuses (a glue can also make a sliver, which is only a warning there).
    for (const ValidationReport& v : {validate(m), validate_soup(q, g)})
      for (IssueKind kind : {IssueKind::kNonManifoldVertex, IssueKind::kNonManifoldEdge,
                             IssueKind::kInconsistentOrientation})
        ASSERT_EQ(v.count(kind), 0u) << v.summary();
  }
}

}  // namespace
}  // namespace remesh

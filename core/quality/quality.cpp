#include "core/quality/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/angles.h"

namespace remesh::quality {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

std::array<Vec3, 3> face_points(const TriMesh& mesh, FaceHandle f) {
  std::array<Vec3, 3> p;
  int i = 0;
  for (auto v : mesh.fv_range(f)) p[i++] = mesh.point(v);
  return p;
}

// Interior angles of a triangle, radians (0 for a degenerate corner).
std::array<double, 3> triangle_angles(const std::array<Vec3, 3>& p) {
  return geometry::triangle_angles(p[0], p[1], p[2]);
}

}  // namespace

double face_min_angle(const TriMesh& mesh, FaceHandle f) {
  const auto t = triangle_angles(face_points(mesh, f));
  return std::min({t[0], t[1], t[2]});
}

double triangle_energy(const Vec3& a, const Vec3& b, const Vec3& c) {
  const double s = (b - a).squaredNorm() + (c - b).squaredNorm() + (a - c).squaredNorm();
  const double area2 = (b - a).cross(c - a).norm();
  if (!(area2 > 0)) return std::numeric_limits<double>::infinity();
  return s / (std::sqrt(3.0) * area2);
}

std::vector<bool> folded_faces(const TriMesh& mesh) {
  // Unnormalized face normals (length = twice the area) and per-vertex sums of them.
  std::vector<Vec3> fn(mesh.n_faces());
  std::vector<Vec3> vsum(mesh.n_vertices(), Vec3::Zero());
  for (auto f : mesh.faces()) {
    const auto p = face_points(mesh, f);
    fn[f.idx()] = (p[1] - p[0]).cross(p[2] - p[0]);
    for (auto v : mesh.fv_range(f)) vsum[v.idx()] += fn[f.idx()];
  }
  std::vector<bool> folded(mesh.n_faces(), false);
  for (auto f : mesh.faces()) {
    // Faces sharing a vertex with f, each counted once: sum over the three vertex fans,
    // then remove the double counts of the edge neighbours and the triple count of f.
    Vec3 nbar = Vec3::Zero();
    for (auto v : mesh.fv_range(f)) nbar += vsum[v.idx()];
    nbar -= 3.0 * fn[f.idx()];
    for (auto g : mesh.ff_range(f)) nbar -= fn[g.idx()];
    const double len = nbar.norm();
    if (len == 0) continue;
    folded[f.idx()] = fn[f.idx()].dot(nbar) < 0;
  }
  return folded;
}

int64_t count_folded(const TriMesh& mesh) {
  const auto f = folded_faces(mesh);
  return std::count(f.begin(), f.end(), true);
}

QualityReport quality_report(const TriMesh& mesh) {
  QualityReport r;
  r.vertices = static_cast<int64_t>(mesh.n_vertices());
  r.faces = static_cast<int64_t>(mesh.n_faces());
  r.edges = static_cast<int64_t>(mesh.n_edges());
  double amin = std::numeric_limits<double>::infinity(), amax = 0;
  for (auto f : mesh.faces()) {
    for (double a : triangle_angles(face_points(mesh, f))) {
      amin = std::min(amin, a);
      amax = std::max(amax, a);
      const int bin = std::clamp(static_cast<int>(a * kRadToDeg / 10.0), 0, 17);
      ++r.angle_histogram[bin];
    }
    const auto p = face_points(mesh, f);
    r.energy += triangle_energy(p[0], p[1], p[2]);
  }
  r.min_angle_deg = mesh.n_faces() ? amin * kRadToDeg : 0;
  r.max_angle_deg = amax * kRadToDeg;
  int vmin = std::numeric_limits<int>::max(), vmax = 0;
  for (auto v : mesh.vertices()) {
    if (mesh.is_boundary(v) || mesh.is_isolated(v)) continue;
    const int val = static_cast<int>(mesh.valence(v));
    vmin = std::min(vmin, val);
    vmax = std::max(vmax, val);
  }
  r.valence_min = vmax ? vmin : 0;
  r.valence_max = vmax;
  double emin = std::numeric_limits<double>::infinity(), emax = 0, esum = 0;
  for (auto e : mesh.edges()) {
    const double l = mesh.calc_edge_length(e);
    emin = std::min(emin, l);
    emax = std::max(emax, l);
    esum += l;
  }
  r.edge_min = mesh.n_edges() ? emin : 0;
  r.edge_max = emax;
  r.edge_mean = mesh.n_edges() ? esum / static_cast<double>(mesh.n_edges()) : 0;
  r.folded = count_folded(mesh);
  return r;
}

double min_angle(const TriMesh& mesh) {
  double amin = std::numeric_limits<double>::infinity();
  for (auto f : mesh.faces())
    for (double a : triangle_angles(face_points(mesh, f))) amin = std::min(amin, a);
  return amin;
}

double mean_edge_length(const TriMesh& mesh) {
  double s = 0;
  for (auto e : mesh.edges()) s += mesh.calc_edge_length(e);
  return mesh.n_edges() ? s / static_cast<double>(mesh.n_edges()) : 0;
}

}  // namespace remesh::quality

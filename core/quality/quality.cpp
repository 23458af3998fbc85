#include "core/quality/quality.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/geometry/angles.h"
#include "core/util/parallel.h"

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

namespace {

/// Fixed chunks, whatever the thread count: per-chunk results combine the same way for 1 or
/// n threads.
constexpr int64_t kChunk = 4096;

int64_t chunks(int64_t n) { return (n + kChunk - 1) / kChunk; }

/// Per-face folded flags as bytes (written by many threads; std::vector<bool> packs bits).
std::vector<char> folded_bytes(const TriMesh& mesh, int threads) {
  // Unnormalized face normals (length = twice the area) and per-vertex sums of them, summed
  // in face order.
  const auto nf = static_cast<int64_t>(mesh.n_faces());
  std::vector<Vec3> fn(mesh.n_faces());
  parallel_chunks(nf, threads, kChunk, [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i) {
      const FaceHandle f(static_cast<int>(i));
      if (mesh.status(f).deleted()) continue;
      const auto p = face_points(mesh, f);
      fn[static_cast<size_t>(i)] = (p[1] - p[0]).cross(p[2] - p[0]);
    }
  });
  std::vector<Vec3> vsum(mesh.n_vertices(), Vec3::Zero());
  for (auto f : mesh.faces())
    for (auto v : mesh.fv_range(f)) vsum[v.idx()] += fn[f.idx()];
  std::vector<char> folded(mesh.n_faces(), 0);
  parallel_chunks(nf, threads, kChunk, [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i) {
      const FaceHandle f(static_cast<int>(i));
      if (mesh.status(f).deleted()) continue;
      // Faces sharing a vertex with f, each counted once: sum over the three vertex fans,
      // then remove the double counts of the edge neighbours and the triple count of f.
      Vec3 nbar = Vec3::Zero();
      for (auto v : mesh.fv_range(f)) nbar += vsum[v.idx()];
      nbar -= 3.0 * fn[f.idx()];
      for (auto g : mesh.ff_range(f)) nbar -= fn[g.idx()];
      const double len = nbar.norm();
      if (len == 0) continue;
      folded[static_cast<size_t>(i)] = fn[f.idx()].dot(nbar) < 0;
    }
  });
  return folded;
}

}  // namespace

std::vector<bool> folded_faces(const TriMesh& mesh, int threads) {
  const auto bytes = folded_bytes(mesh, threads);
  return std::vector<bool>(bytes.begin(), bytes.end());
}

int64_t count_folded(const TriMesh& mesh, int threads) {
  const auto f = folded_bytes(mesh, threads);
  return std::count(f.begin(), f.end(), 1);
}

QualityReport quality_report(const TriMesh& mesh, int threads) {
  QualityReport r;
  r.vertices = static_cast<int64_t>(mesh.n_vertices());
  r.faces = static_cast<int64_t>(mesh.n_faces());
  r.edges = static_cast<int64_t>(mesh.n_edges());
  // Per chunk of faces: extreme angles and histogram counts (combined in any order); energies
  // per face, summed in face order below.
  struct FacePart {
    double amin = std::numeric_limits<double>::infinity(), amax = 0;
    std::array<int64_t, 18> histogram{};
  };
  const auto nf = static_cast<int64_t>(mesh.n_faces());
  std::vector<FacePart> face_parts(static_cast<size_t>(chunks(nf)));
  std::vector<double> energy(mesh.n_faces(), 0.0);
  parallel_chunks(nf, threads, kChunk, [&](int64_t b, int64_t e, int) {
    FacePart part;  // (a local: neighbouring parts share cache lines)
    for (int64_t i = b; i < e; ++i) {
      const FaceHandle f(static_cast<int>(i));
      if (mesh.status(f).deleted()) continue;
      const auto p = face_points(mesh, f);
      for (double a : triangle_angles(p)) {
        part.amin = std::min(part.amin, a);
        part.amax = std::max(part.amax, a);
        ++part.histogram[static_cast<size_t>(std::clamp(static_cast<int>(a * kRadToDeg / 10.0), 0, 17))];
      }
      energy[static_cast<size_t>(i)] = triangle_energy(p[0], p[1], p[2]);
    }
    face_parts[static_cast<size_t>(b / kChunk)] = part;
  });
  double amin = std::numeric_limits<double>::infinity(), amax = 0;
  for (const FacePart& part : face_parts) {
    amin = std::min(amin, part.amin);
    amax = std::max(amax, part.amax);
    for (size_t k = 0; k < part.histogram.size(); ++k) r.angle_histogram[k] += part.histogram[k];
  }
  for (auto f : mesh.faces()) r.energy += energy[static_cast<size_t>(f.idx())];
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
  const auto ne = static_cast<int64_t>(mesh.n_edges());
  std::vector<double> length(mesh.n_edges(), 0.0);
  parallel_chunks(ne, threads, kChunk, [&](int64_t b, int64_t e, int) {
    for (int64_t i = b; i < e; ++i) {
      const EdgeHandle edge(static_cast<int>(i));
      if (!mesh.status(edge).deleted()) length[static_cast<size_t>(i)] = mesh.calc_edge_length(edge);
    }
  });
  double emin = std::numeric_limits<double>::infinity(), emax = 0, esum = 0;
  for (auto e : mesh.edges()) {
    const double l = length[static_cast<size_t>(e.idx())];
    emin = std::min(emin, l);
    emax = std::max(emax, l);
    esum += l;
  }
  r.edge_min = mesh.n_edges() ? emin : 0;
  r.edge_max = emax;
  r.edge_mean = mesh.n_edges() ? esum / static_cast<double>(mesh.n_edges()) : 0;
  r.folded = count_folded(mesh, threads);
  return r;
}

double min_angle(const TriMesh& mesh, int threads) {
  const auto nf = static_cast<int64_t>(mesh.n_faces());
  std::vector<double> part(static_cast<size_t>(chunks(nf)), std::numeric_limits<double>::infinity());
  parallel_chunks(nf, threads, kChunk, [&](int64_t b, int64_t e, int) {
    double amin = std::numeric_limits<double>::infinity();
    for (int64_t i = b; i < e; ++i) {
      const FaceHandle f(static_cast<int>(i));
      if (mesh.status(f).deleted()) continue;
      for (double a : triangle_angles(face_points(mesh, f))) amin = std::min(amin, a);
    }
    part[static_cast<size_t>(b / kChunk)] = amin;
  });
  double amin = std::numeric_limits<double>::infinity();
  for (double a : part) amin = std::min(amin, a);
  return amin;
}

double mean_edge_length(const TriMesh& mesh) {
  double s = 0;
  for (auto e : mesh.edges()) s += mesh.calc_edge_length(e);
  return mesh.n_edges() ? s / static_cast<double>(mesh.n_edges()) : 0;
}

}  // namespace remesh::quality

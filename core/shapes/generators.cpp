#include "core/shapes/generators.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/util/errors.h"

namespace remesh::shapes {
namespace {

using Faces = std::vector<std::array<int, 3>>;

// Signed volume of a closed triangle soup (positive when outward oriented).
double signed_volume(const std::vector<Vec3>& pts, const Faces& faces) {
  double v = 0.0;
  for (const auto& f : faces) v += pts[f[0]].dot(pts[f[1]].cross(pts[f[2]]));
  return v / 6.0;
}

// ---- Marching tetrahedra -------------------------------------------------------------------

class MarchingTets {
 public:
  MarchingTets(const ImplicitSurface& surface, double g) : g_(g) {
    const auto box = surface.bounding_box();
    const double shift = 0.1234 * g;
    for (int a = 0; a < 3; ++a) {
      // Nodes on the lattice g Z + shift, at least two cells beyond the box on each side.
      const double lo = std::floor((box.min()[a] - shift) / g) - 2.0;
      const double hi = std::ceil((box.max()[a] - shift) / g) + 2.0;
      origin_[a] = lo * g + shift;
      n_[a] = static_cast<int64_t>(hi - lo) + 1;
    }
    const int64_t total = n_[0] * n_[1] * n_[2];
    if (total > 400'000'000)
      throw LimitExceeded("marching_mesh: grid of " + std::to_string(total) +
                          " nodes for spacing " + std::to_string(g) + " is too large");
    values_.resize(static_cast<size_t>(total));
    for (int64_t k = 0; k < n_[2]; ++k)
      for (int64_t j = 0; j < n_[1]; ++j)
        for (int64_t i = 0; i < n_[0]; ++i) values_[index(i, j, k)] = surface.value(node(i, j, k));
  }

  void extract(std::vector<Vec3>& pts, Faces& faces) {
    // Kuhn (Freudenthal) split of the cube into 6 tets along the diagonal 0 -> (1,1,1): one per
    // axis order; it matches across neighbouring cubes, so the extraction is watertight.
    static constexpr std::array<std::array<int, 3>, 6> kOrders = {
        {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}}};
    std::array<std::array<std::array<int, 3>, 4>, 6> tets{};
    std::array<int, 6> orient{};
    for (int t = 0; t < 6; ++t) {
      std::array<int, 3> c{0, 0, 0};
      tets[t][0] = c;
      for (int s = 0; s < 3; ++s) {
        c[kOrders[t][s]] = 1;
        tets[t][s + 1] = c;
      }
      // det(e_o0, e_o1, e_o2) = sign of the axis permutation.
      const auto& o = kOrders[t];
      const int inversions = (o[0] > o[1]) + (o[0] > o[2]) + (o[1] > o[2]);
      orient[t] = inversions % 2 == 0 ? 1 : -1;
    }
    pts_ = &pts;
    faces_ = &faces;
    for (int64_t k = 0; k + 1 < n_[2]; ++k)
      for (int64_t j = 0; j + 1 < n_[1]; ++j)
        for (int64_t i = 0; i + 1 < n_[0]; ++i) {
          int n_in = 0;
          for (int c = 0; c < 8; ++c)
            n_in += inside(index(i + (c & 1), j + ((c >> 1) & 1), k + ((c >> 2) & 1)));
          if (n_in == 0 || n_in == 8) continue;
          for (int t = 0; t < 6; ++t) {
            std::array<int64_t, 4> v{};
            for (int s = 0; s < 4; ++s)
              v[s] = index(i + tets[t][s][0], j + tets[t][s][1], k + tets[t][s][2]);
            tet(v, orient[t]);
          }
        }
  }

 private:
  int64_t index(int64_t i, int64_t j, int64_t k) const { return i + n_[0] * (j + n_[1] * k); }
  Vec3 node(int64_t i, int64_t j, int64_t k) const {
    return origin_ +
           g_ * Vec3(static_cast<double>(i), static_cast<double>(j), static_cast<double>(k));
  }
  Vec3 node(int64_t idx) const {
    return node(idx % n_[0], (idx / n_[0]) % n_[1], idx / (n_[0] * n_[1]));
  }
  bool inside(int64_t idx) const { return values_[idx] < 0.0; }

  // The vertex where grid edge (a, b) crosses F = 0, created once per grid edge.
  int crossing(int64_t a, int64_t b) {
    if (a > b) std::swap(a, b);
    const uint64_t key =
        static_cast<uint64_t>(a) * static_cast<uint64_t>(values_.size()) + static_cast<uint64_t>(b);
    const auto [it, inserted] = edge_vertex_.try_emplace(key, static_cast<int>(pts_->size()));
    if (inserted) {
      const double fa = values_[a], fb = values_[b];
      const double t = fa / (fa - fb);
      const Vec3 pa = node(a), pb = node(b);
      pts_->push_back(pa + t * (pb - pa));
    }
    return it->second;
  }

  void tri(int a, int b, int c, bool flip) {
    faces_->push_back(flip ? std::array<int, 3>{a, c, b} : std::array<int, 3>{a, b, c});
  }

  // One tet (v0..v3) of orientation sign s. For a lone vertex L first in a positively oriented
  // order (L, o1, o2, o3), the triangle (Lo1, Lo2, Lo3) faces away from L; for two inside
  // vertices (a, b | c, d) in a positive order, the quad (ac, ad, bd, bc) faces away from a, b.
  void tet(std::array<int64_t, 4> v, int s) {
    // Stable partition: inside vertices first, tracking the permutation parity.
    int n_in = 0;
    for (int x = 0; x < 4; ++x) {
      if (!inside(v[x])) continue;
      for (int y = x; y > n_in; --y) {
        std::swap(v[y], v[y - 1]);
        s = -s;
      }
      ++n_in;
    }
    if (n_in == 0 || n_in == 4) return;
    if (n_in == 1 || n_in == 3) {
      if (n_in == 3) {  // lone outside vertex v3: move it to the front (a 4-cycle, odd)
        v = {v[3], v[0], v[1], v[2]};
        s = -s;
      }
      const int p1 = crossing(v[0], v[1]), p2 = crossing(v[0], v[2]), p3 = crossing(v[0], v[3]);
      // Faces away from v0 iff s > 0; we want away from inside (n_in == 1) or toward v0.
      const bool away = s > 0;
      tri(p1, p2, p3, away != (n_in == 1));
      return;
    }
    const int ac = crossing(v[0], v[2]), ad = crossing(v[0], v[3]);
    const int bc = crossing(v[1], v[2]), bd = crossing(v[1], v[3]);
    const bool flip = s < 0;
    const auto& p = *pts_;
    if ((p[ac] - p[bd]).squaredNorm() <= (p[ad] - p[bc]).squaredNorm()) {
      tri(ac, ad, bd, flip);
      tri(ac, bd, bc, flip);
    } else {
      tri(ac, ad, bc, flip);
      tri(ad, bd, bc, flip);
    }
  }

  double g_;
  Vec3 origin_;
  std::array<int64_t, 3> n_{};
  std::vector<double> values_;
  std::unordered_map<uint64_t, int> edge_vertex_;
  std::vector<Vec3>* pts_ = nullptr;
  Faces* faces_ = nullptr;
};

int find(std::vector<int>& parent, int x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

// Welds vertices closer than tol (along triangle edges), drops collapsed and zero-area
// triangles and pairs of coincident triangles, and compacts the vertex array.
void weld_and_clean(std::vector<Vec3>& pts, Faces& faces, double tol) {
  std::vector<int> parent(pts.size());
  std::iota(parent.begin(), parent.end(), 0);
  const double tol2 = tol * tol;
  for (const auto& f : faces)
    for (int e = 0; e < 3; ++e) {
      const int a = f[e], b = f[(e + 1) % 3];
      if ((pts[a] - pts[b]).squaredNorm() < tol2) {
        const int ra = find(parent, a), rb = find(parent, b);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
      }
    }
  Faces kept;
  kept.reserve(faces.size());
  for (auto f : faces) {
    for (int& i : f) i = find(parent, i);
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) continue;
    if ((pts[f[1]] - pts[f[0]]).cross(pts[f[2]] - pts[f[0]]).squaredNorm() == 0.0) continue;
    kept.push_back(f);
  }
  // Two triangles on the same three vertices (possible only after welding) cancel out.
  std::unordered_map<uint64_t, std::vector<size_t>> by_set;
  const auto n = static_cast<uint64_t>(pts.size());
  for (size_t t = 0; t < kept.size(); ++t) {
    auto s = kept[t];
    std::sort(s.begin(), s.end());
    by_set[(static_cast<uint64_t>(s[0]) * n + static_cast<uint64_t>(s[1])) * n +
           static_cast<uint64_t>(s[2])]
        .push_back(t);
  }
  std::vector<bool> drop(kept.size(), false);
  for (const auto& [key, list] : by_set)
    if (list.size() > 1)
      for (size_t t : list) drop[t] = true;
  std::vector<int> remap(pts.size(), -1);
  std::vector<Vec3> new_pts;
  Faces new_faces;
  for (size_t t = 0; t < kept.size(); ++t) {
    if (drop[t]) continue;
    auto f = kept[t];
    for (int& i : f) {
      if (remap[i] < 0) {
        remap[i] = static_cast<int>(new_pts.size());
        new_pts.push_back(pts[i]);
      }
      i = remap[i];
    }
    new_faces.push_back(f);
  }
  pts = std::move(new_pts);
  faces = std::move(new_faces);
}

}  // namespace

TriMesh latlong_mesh(const ImplicitSurface& surface, int n_theta, int n_phi) {
  if (n_theta < 2 || n_phi < 3)
    throw InvalidInput("latlong_mesh: need n_theta >= 2 and n_phi >= 3 (got " +
                       std::to_string(n_theta) + " x " + std::to_string(n_phi) + ")");
  const auto at = [&](double theta, double phi) {
    const auto p = surface.radial_point(theta, phi);
    if (!p) throw InvalidInput("latlong_mesh: " + surface.spec() + " is not star-shaped");
    return *p;
  };
  const double pi = M_PI;
  std::vector<Vec3> pts;
  pts.reserve(static_cast<size_t>(n_theta - 1) * n_phi + 2);
  pts.push_back(at(0.0, 0.0));  // north pole, vertex 0
  for (int i = 1; i < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) pts.push_back(at(i * pi / n_theta, 2.0 * pi * j / n_phi));
  const int south = static_cast<int>(pts.size());
  pts.push_back(at(pi, 0.0));
  const auto ring = [&](int i, int j) { return 1 + (i - 1) * n_phi + (j % n_phi); };
  Faces faces;
  faces.reserve(2 * static_cast<size_t>(n_theta - 1) * n_phi);
  for (int j = 0; j < n_phi; ++j) faces.push_back({0, ring(1, j), ring(1, j + 1)});
  for (int i = 1; i + 1 < n_theta; ++i)
    for (int j = 0; j < n_phi; ++j) {
      faces.push_back({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1)});
      faces.push_back({ring(i, j), ring(i + 1, j + 1), ring(i, j + 1)});
    }
  for (int j = 0; j < n_phi; ++j)
    faces.push_back({ring(n_theta - 1, j), south, ring(n_theta - 1, j + 1)});
  return mesh_from_arrays(pts, faces);
}

TriMesh icosphere(int level, double radius) {
  if (level < 0 || level > 10)
    throw InvalidInput("icosphere: level must be in [0, 10] (got " + std::to_string(level) + ")");
  if (!std::isfinite(radius) || radius <= 0.0)
    throw InvalidInput("icosphere: radius must be finite and positive");
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<Vec3> pts = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                           {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                           {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  Faces faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                 {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                 {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                 {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  for (auto& p : pts) p.normalize();
  for (int l = 0; l < level; ++l) {
    std::unordered_map<uint64_t, int> mid;
    const auto midpoint = [&](int a, int b) {
      const uint64_t key =
          (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint64_t>(std::max(a, b));
      const auto [it, inserted] = mid.try_emplace(key, static_cast<int>(pts.size()));
      if (inserted) pts.push_back((pts[a] + pts[b]).normalized());
      return it->second;
    };
    Faces next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const int ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces = std::move(next);
  }
  for (auto& p : pts) p *= radius;
  return mesh_from_arrays(pts, faces);
}

TriMesh marching_mesh(const ImplicitSurface& surface, double spacing) {
  if (!std::isfinite(spacing) || spacing <= 0.0)
    throw InvalidInput("marching_mesh: spacing must be finite and positive");
  std::vector<Vec3> pts;
  Faces faces;
  {
    MarchingTets mt(surface, spacing);
    mt.extract(pts, faces);
  }
  weld_and_clean(pts, faces, 1e-10 * spacing);
  if (faces.empty())
    throw InvalidInput("marching_mesh: no surface found at spacing " + std::to_string(spacing));
  if (signed_volume(pts, faces) < 0.0)  // cannot happen with the case table; kept as a guard
    for (auto& f : faces) std::swap(f[1], f[2]);
  for (auto& p : pts) p = surface.closest_point(p);
  TriMesh mesh = mesh_from_arrays(pts, faces);
  for (auto h : mesh.halfedges())
    if (mesh.is_boundary(h))
      throw SolverError("marching_mesh: extraction of " + surface.spec() + " at spacing " +
                        std::to_string(spacing) + " is not closed");
  return mesh;
}

void perturb(TriMesh& mesh, const ImplicitSurface& surface, double amplitude, uint32_t seed) {
  std::mt19937 rng(seed);
  // U(0,1) from the raw 32-bit output, so the sequence is the same with every standard library.
  const auto uniform = [&rng] { return (static_cast<double>(rng()) + 0.5) / 4294967296.0; };
  for (auto v : mesh.vertices()) {
    const double r = amplitude * uniform();
    const double z = 2.0 * uniform() - 1.0;
    const double phi = 2.0 * M_PI * uniform();
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Vec3 u(s * std::cos(phi), s * std::sin(phi), z);
    mesh.set_point(v, surface.closest_point(mesh.point(v) + r * u));
  }
}

}  // namespace remesh::shapes

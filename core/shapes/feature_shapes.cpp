#include "core/shapes/feature_shapes.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/util/errors.h"
#include "core/util/format.h"

namespace remesh::shapes {
namespace {

bool on_side(const Vec3& x, double r, double l) {
  return std::hypot(x.x(), x.y()) - r >= std::abs(x.z()) - l;
}

/// Triangles between two rings ordered by angle (ids and angles, increasing, within 2 pi).
void stitch(const std::vector<int>& A, const std::vector<double>& a, const std::vector<int>& B,
            const std::vector<double>& b, std::vector<std::array<int, 3>>& faces) {
  const size_t na = A.size(), nb = B.size();
  auto phi_a = [&](size_t i) { return a[i % na] + static_cast<double>(i / na) * 2 * M_PI; };
  auto phi_b = [&](size_t k) { return b[k % nb] + static_cast<double>(k / nb) * 2 * M_PI; };
  size_t i = 0, k = 0;
  while (i < na || k < nb) {
    if (nb == 1 || (i < na && (k >= nb || phi_a(i + 1) < phi_b(k + 1)))) {
      faces.push_back({A[i % na], B[k % nb], A[(i + 1) % na]});
      ++i;
      if (nb == 1 && i >= na) break;
    } else {
      faces.push_back({A[i % na], B[k % nb], B[(k + 1) % nb]});
      ++k;
    }
  }
}

}  // namespace

CappedCylinder::CappedCylinder(double r, double l) : r_(r), l_(l) {
  if (!(std::isfinite(r) && r > 0 && std::isfinite(l) && l > 0))
    throw InvalidInput("cylinder: r and L must be finite and > 0");
}

double CappedCylinder::value(const Vec3& x) const {
  return std::max(std::hypot(x.x(), x.y()) - r_, std::abs(x.z()) - l_);
}

Vec3 CappedCylinder::gradient(const Vec3& x) const {
  const double rho = std::hypot(x.x(), x.y());
  if (on_side(x, r_, l_) && rho > 0) return Vec3(x.x() / rho, x.y() / rho, 0);
  return Vec3(0, 0, x.z() >= 0 ? 1 : -1);
}

Eigen::Matrix3d CappedCylinder::hessian(const Vec3& x) const {
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  const double rho = std::hypot(x.x(), x.y());
  if (on_side(x, r_, l_) && rho > 0) {
    const double r3 = rho * rho * rho;
    h(0, 0) = x.y() * x.y() / r3;
    h(0, 1) = h(1, 0) = -x.x() * x.y() / r3;
    h(1, 1) = x.x() * x.x() / r3;
  }
  return h;
}

Vec3 CappedCylinder::closest_point(const Vec3& p) const {
  const double rho = std::hypot(p.x(), p.y());
  const Vec3 dir = rho > 0 ? Vec3(p.x() / rho, p.y() / rho, 0) : Vec3(1, 0, 0);
  const Vec3 side = r_ * dir + Vec3(0, 0, std::clamp(p.z(), -l_, l_));
  const Vec3 cap = std::min(rho, r_) * dir + Vec3(0, 0, p.z() >= 0 ? l_ : -l_);
  return (side - p).squaredNorm() <= (cap - p).squaredNorm() ? side : cap;
}

Eigen::AlignedBox3d CappedCylinder::bounding_box() const {
  return {Vec3(-r_, -r_, -l_), Vec3(r_, r_, l_)};
}

std::string CappedCylinder::spec() const {
  return "cylinder:r=" + decimal_17g(r_) + ",L=" + decimal_17g(l_);
}

std::optional<double> CappedCylinder::feature_distance(const Vec3& p) const {
  return std::hypot(std::hypot(p.x(), p.y()) - r_, std::abs(p.z()) - l_);
}

TriMesh capped_cylinder_mesh(const CappedCylinder& shape, double h, double jitter, uint32_t seed) {
  if (!(std::isfinite(h) && h > 0)) throw InvalidInput("capped_cylinder_mesh: h must be > 0");
  if (!(jitter >= 0 && jitter <= 0.6))
    throw InvalidInput("capped_cylinder_mesh: jitter must be in [0, 0.6]");
  const double r = shape.radius(), l = shape.half_length();
  std::mt19937 rng(seed);
  const auto u = [&] { return (static_cast<double>(rng()) + 0.5) / 4294967296.0 - 0.5; };
  std::vector<Vec3> pts;
  struct Ring {
    std::vector<int> ids;
    std::vector<double> phi;
  };
  auto ring = [&](int n, double offset, auto&& place) {
    Ring g;
    for (int i = 0; i < n; ++i) {
      const double phi = 2 * M_PI * (i + offset + jitter * u()) / n;
      g.ids.push_back(static_cast<int>(pts.size()));
      g.phi.push_back(phi);
      pts.push_back(place(phi));
    }
    return g;
  };
  const int n = std::max(8, static_cast<int>(std::lround(2 * M_PI * r / h)));
  const int q = std::max(2, static_cast<int>(std::lround(2 * l / h)));
  const int m = std::max(1, static_cast<int>(std::lround(r / h)));
  std::vector<Ring> side;
  for (int k = 0; k <= q; ++k) {
    const bool rim = k == 0 || k == q;
    side.push_back(ring(n, 0.5 * (k % 2), [&](double phi) {
      const double z = -l + 2 * l * (k + (rim ? 0.0 : jitter * u())) / q;
      return Vec3(r * std::cos(phi), r * std::sin(phi), z);
    }));
  }
  std::vector<std::array<int, 3>> faces;
  for (int k = 0; k < q; ++k) stitch(side[k].ids, side[k].phi, side[k + 1].ids, side[k + 1].phi, faces);
  for (const double zc : {l, -l}) {
    // Cap rings from the crease inwards, then the centre.
    const Ring& rim = zc > 0 ? side[static_cast<size_t>(q)] : side[0];
    std::vector<Ring> rings{rim};
    for (int j = m - 1; j >= 1; --j) {
      const int nj = std::max(6, static_cast<int>(std::lround(2 * M_PI * r * j / m / h)));
      rings.push_back(ring(nj, 0.5 * (j % 2), [&](double phi) {
        const double rho = r * (j + jitter * u()) / m;
        return Vec3(rho * std::cos(phi), rho * std::sin(phi), zc);
      }));
    }
    Ring centre;
    centre.ids.push_back(static_cast<int>(pts.size()));
    centre.phi.push_back(0);
    pts.push_back(Vec3(0, 0, zc));
    rings.push_back(centre);
    for (size_t j = 0; j + 1 < rings.size(); ++j)
      stitch(rings[j].ids, rings[j].phi, rings[j + 1].ids, rings[j + 1].phi, faces);
  }
  // Outward orientation, face by face.
  for (auto& f : faces) {
    const Vec3 c = (pts[f[0]] + pts[f[1]] + pts[f[2]]) / 3.0;
    const Vec3 nf = (pts[f[1]] - pts[f[0]]).cross(pts[f[2]] - pts[f[0]]);
    if (nf.dot(shape.gradient(c)) < 0) std::swap(f[1], f[2]);
  }
  return mesh_from_arrays(pts, faces);
}

}  // namespace remesh::shapes

#include "core/shapes/implicit_surface.h"

#include <Eigen/LU>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include "core/shapes/feature_shapes.h"
#include "core/shapes/reference_surfaces.h"
#include "core/util/errors.h"

namespace remesh::shapes {

// ---- Generic quantities --------------------------------------------------------------------

double goldman_mean_curvature(const Vec3& g, const Eigen::Matrix3d& h) {
  const double g2 = g.squaredNorm();
  return (g.dot(h * g) - g2 * h.trace()) / (2.0 * g2 * std::sqrt(g2));
}

double goldman_gauss_curvature(const Vec3& g, const Eigen::Matrix3d& h) {
  // adj(h) = cofactor matrix transposed; h is symmetric so adj(h) is too.
  Eigen::Matrix3d adj;
  adj(0, 0) = h(1, 1) * h(2, 2) - h(1, 2) * h(2, 1);
  adj(0, 1) = h(0, 2) * h(2, 1) - h(0, 1) * h(2, 2);
  adj(0, 2) = h(0, 1) * h(1, 2) - h(0, 2) * h(1, 1);
  adj(1, 0) = h(1, 2) * h(2, 0) - h(1, 0) * h(2, 2);
  adj(1, 1) = h(0, 0) * h(2, 2) - h(0, 2) * h(2, 0);
  adj(1, 2) = h(0, 2) * h(1, 0) - h(0, 0) * h(1, 2);
  adj(2, 0) = h(1, 0) * h(2, 1) - h(1, 1) * h(2, 0);
  adj(2, 1) = h(0, 1) * h(2, 0) - h(0, 0) * h(2, 1);
  adj(2, 2) = h(0, 0) * h(1, 1) - h(0, 1) * h(1, 0);
  const double g2 = g.squaredNorm();
  return g.dot(adj * g) / (g2 * g2);
}

Vec3 generic_closest_point(const ImplicitSurface& surface, const Vec3& p) {
  Vec3 q = p;
  for (int k = 0; k < 3; ++k) {
    const Vec3 g = surface.gradient(q);
    const double g2 = g.squaredNorm();
    if (!(g2 > 0.0)) break;
    q -= (surface.value(q) / g2) * g;
  }
  const Vec3 g0 = surface.gradient(q);
  double lambda = (p - q).dot(g0) / g0.squaredNorm();
  for (int k = 0; k < 20; ++k) {
    const Vec3 g = surface.gradient(q);
    const Eigen::Matrix3d h = surface.hessian(q);
    Eigen::Matrix4d jac;
    jac.topLeftCorner<3, 3>() = Eigen::Matrix3d::Identity() + lambda * h;
    jac.topRightCorner<3, 1>() = g;
    jac.bottomLeftCorner<1, 3>() = g.transpose();
    jac(3, 3) = 0.0;
    Eigen::Vector4d rhs;
    rhs.head<3>() = -(q - p + lambda * g);
    rhs[3] = -surface.value(q);
    const Eigen::Vector4d step = jac.partialPivLu().solve(rhs);
    if (!step.allFinite()) break;
    q += step.head<3>();
    lambda += step[3];
    if (step.head<3>().norm() < 1e-14) break;
  }
  if (!q.allFinite())
    throw SolverError("closest point on " + surface.spec() + ": iteration diverged");
  return q;
}

Vec3 ImplicitSurface::closest_point(const Vec3& p) const { return generic_closest_point(*this, p); }

Vec3 ImplicitSurface::normal(const Vec3& p) const {
  return gradient(closest_point(p)).normalized();
}

double ImplicitSurface::mean_curvature(const Vec3& p) const {
  const Vec3 q = closest_point(p);
  return goldman_mean_curvature(gradient(q), hessian(q));
}

double ImplicitSurface::gauss_curvature(const Vec3& p) const {
  const Vec3 q = closest_point(p);
  return goldman_gauss_curvature(gradient(q), hessian(q));
}

std::optional<double> ImplicitSurface::feature_distance(const Vec3& /*p*/) const {
  return std::nullopt;
}

std::optional<Vec3> ImplicitSurface::radial_point(double /*theta*/, double /*phi*/) const {
  return std::nullopt;
}

// ---- parse_reference -----------------------------------------------------------------------

namespace {

struct ShapeSpec {
  const char* name;
  std::vector<std::pair<std::string, double>> params;  // name, default (in order)
};

std::string names(const ShapeSpec& s) {
  std::string out;
  for (const auto& [n, d] : s.params) out += (out.empty() ? "" : ", ") + n;
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

}  // namespace

std::unique_ptr<ImplicitSurface> parse_reference(std::string_view spec) {
  const std::string where = "reference surface '" + std::string(spec) + "': ";
  const std::vector<ShapeSpec> shapes = {
      {"sphere", {{"r", 1.0}}},
      {"torus", {{"R", 1.0}, {"r", 0.3}}},
      {"ellipsoid", {{"a", 1.0}, {"b", 2.0}, {"c", 3.0}}},
      {"harmonic", {{"eps", 0.5}}},
      {"cylinder", {{"r", 1.0}, {"L", 1.0}}},
  };
  const size_t colon = spec.find(':');
  const std::string_view name = trim(spec.substr(0, colon));
  const ShapeSpec* shape = nullptr;
  for (const auto& s : shapes)
    if (name == s.name) shape = &s;
  if (shape == nullptr)
    throw InvalidInput(where + "unknown shape '" + std::string(name) +
                       "' (expected sphere, torus, ellipsoid, harmonic or cylinder)");

  std::vector<double> values;
  std::vector<bool> given(shape->params.size(), false);
  for (const auto& [n, d] : shape->params) values.push_back(d);
  if (colon != std::string_view::npos) {
    std::string_view rest = spec.substr(colon + 1);
    if (trim(rest).empty()) throw InvalidInput(where + "empty parameter list after ':'");
    while (true) {
      const size_t comma = rest.find(',');
      const std::string_view item = trim(rest.substr(0, comma));
      const size_t eq = item.find('=');
      if (eq == std::string_view::npos)
        throw InvalidInput(where + "parameter '" + std::string(item) +
                           "' is not of the form name=value");
      const std::string key(trim(item.substr(0, eq)));
      const std::string_view num = trim(item.substr(eq + 1));
      size_t k = 0;
      while (k < shape->params.size() && shape->params[k].first != key) ++k;
      if (k == shape->params.size())
        throw InvalidInput(where + "unknown parameter '" + key + "' for " + shape->name +
                           " (expected " + names(*shape) + ")");
      if (given[k]) throw InvalidInput(where + "parameter '" + key + "' given twice");
      double v = 0.0;
      const auto res = std::from_chars(num.data(), num.data() + num.size(), v);
      if (num.empty() || res.ec != std::errc() || res.ptr != num.data() + num.size() ||
          !std::isfinite(v))
        throw InvalidInput(where + "bad number '" + std::string(num) + "' for parameter '" + key +
                           "'");
      values[k] = v;
      given[k] = true;
      if (comma == std::string_view::npos) break;
      rest = rest.substr(comma + 1);
    }
  }
  try {
    const std::string_view n = shape->name;
    if (n == "sphere") return std::make_unique<Sphere>(values[0]);
    if (n == "torus") return std::make_unique<Torus>(values[0], values[1]);
    if (n == "ellipsoid") return std::make_unique<Ellipsoid>(values[0], values[1], values[2]);
    if (n == "cylinder") return std::make_unique<CappedCylinder>(values[0], values[1]);
    return std::make_unique<HarmonicSurface>(values[0]);
  } catch (const InvalidInput& e) {
    throw InvalidInput(where + e.what());
  }
}

}  // namespace remesh::shapes

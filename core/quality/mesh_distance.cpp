#include "core/quality/mesh_distance.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/parallel.h"

namespace remesh::quality {
namespace {

long long key(const std::array<long, 3>& c) {
  return (static_cast<long long>(c[0]) * 73856093LL) ^ (static_cast<long long>(c[1]) * 19349663LL) ^
         (static_cast<long long>(c[2]) * 83492791LL);
}

}  // namespace

Vec3 closest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

MeshDistance::MeshDistance(const TriMesh& mesh, double radius)
    : radius_(radius), cell_(kCellRadii * radius) {
  std::vector<FaceHandle> live;
  live.reserve(mesh.n_faces());
  for (auto f : mesh.faces())
    if (!mesh.status(f).deleted()) live.push_back(f);
  tris_.resize(live.size());
  // The (cell, triangle) entries in fixed chunks of triangles on the job's threads, joined in
  // chunk order: the list a serial loop makes, on any number of threads.
  constexpr int64_t kChunk = 4096;
  const auto n = static_cast<int64_t>(live.size());
  std::vector<std::vector<std::pair<long long, int>>> parts(static_cast<size_t>((n + kChunk - 1) / kChunk));
  parallel_chunks(n, 0, kChunk, [&](int64_t b, int64_t e, int) {
    auto& part = parts[static_cast<size_t>(b / kChunk)];
    for (int64_t i = b; i < e; ++i) {
      std::array<Vec3, 3>& t = tris_[static_cast<size_t>(i)];
      size_t k = 0;
      for (auto v : mesh.fv_range(live[static_cast<size_t>(i)])) t[k++] = mesh.point(v);
      const Vec3 lo = t[0].cwiseMin(t[1]).cwiseMin(t[2]), hi = t[0].cwiseMax(t[1]).cwiseMax(t[2]);
      const auto a = cell(lo), c = cell(hi);
      for (long x = a[0]; x <= c[0]; ++x)
        for (long y = a[1]; y <= c[1]; ++y)
          for (long z = a[2]; z <= c[2]; ++z) part.emplace_back(key({x, y, z}), static_cast<int>(i));
    }
  });
  std::vector<std::pair<long long, int>> entries;
  size_t total = 0;
  for (const auto& part : parts) total += part.size();
  entries.reserve(total);
  for (const auto& part : parts) entries.insert(entries.end(), part.begin(), part.end());
  std::vector<std::vector<std::pair<long long, int>>>().swap(parts);
  parallel_sort(entries, 0);  // equivalent entries are equal: the same order on any threads
  ids_.reserve(entries.size());
  for (size_t i = 0; i < entries.size(); ++i) {
    if (i == 0 || entries[i].first != entries[i - 1].first) {
      keys_.push_back(entries[i].first);
      start_.push_back(static_cast<int>(i));
    }
    ids_.push_back(entries[i].second);
  }
  start_.push_back(static_cast<int>(ids_.size()));
}

std::span<const int> MeshDistance::faces_in(const std::array<long, 3>& c) const {
  const long long k = key(c);
  const auto it = std::lower_bound(keys_.begin(), keys_.end(), k);
  if (it == keys_.end() || *it != k) return {};
  const auto i = static_cast<size_t>(it - keys_.begin());
  return {ids_.data() + start_[i], static_cast<size_t>(start_[i + 1] - start_[i])};
}

double MeshDistance::operator()(const Vec3& p) const {
  const auto a = cell(p - Vec3::Constant(radius_)), b = cell(p + Vec3::Constant(radius_));
  double best = std::numeric_limits<double>::infinity();
  for (long x = a[0]; x <= b[0]; ++x)
    for (long y = a[1]; y <= b[1]; ++y)
      for (long z = a[2]; z <= b[2]; ++z)
        for (int id : faces_in({x, y, z})) {
          const auto& t = tris_[static_cast<size_t>(id)];
          best = std::min(best, (p - closest_on_triangle(p, t[0], t[1], t[2])).norm());
        }
  return best <= radius_ ? best : std::numeric_limits<double>::infinity();
}

double MeshDistance::max_from_vertices(const TriMesh& other) const {
  double worst = 0;
  for (auto v : other.vertices())
    if (!other.status(v).deleted() && !other.is_isolated(v))
      worst = std::max(worst, (*this)(other.point(v)));
  return worst;
}

bool MeshDistance::within(const Vec3& p) const {
  const double r2 = radius_ * radius_;
  auto hit = [&](const std::array<long, 3>& c) {
    for (int id : faces_in(c)) {
      const auto& t = tris_[static_cast<size_t>(id)];
      if ((p - closest_on_triangle(p, t[0], t[1], t[2])).squaredNorm() <= r2) return true;
    }
    return false;
  };
  const auto c = cell(p);
  if (hit(c)) return true;
  const auto a = cell(p - Vec3::Constant(radius_)), b = cell(p + Vec3::Constant(radius_));
  for (long x = a[0]; x <= b[0]; ++x)
    for (long y = a[1]; y <= b[1]; ++y)
      for (long z = a[2]; z <= b[2]; ++z)
        if (std::array<long, 3>{x, y, z} != c && hit({x, y, z})) return true;
  return false;
}

bool MeshDistance::covers(const TriMesh& other) const { return uncovered(other, 1).empty(); }

std::vector<Vec3> MeshDistance::uncovered(const TriMesh& other, size_t limit) const {
  // Blocks of vertices tested on the job's threads, then taken in vertex order: the first
  // `limit` uncovered ones, as a serial scan finds them (which stops as soon as it has them).
  constexpr int64_t kBlock = 16384, kChunk = 1024;
  std::vector<Vec3> out;
  const auto nv = static_cast<int64_t>(other.n_vertices());
  std::vector<char> far(static_cast<size_t>(std::min(nv, kBlock)));
  for (int64_t start = 0; start < nv && out.size() < limit; start += kBlock) {
    const int64_t n = std::min(kBlock, nv - start);
    parallel_chunks(n, 0, kChunk, [&](int64_t b, int64_t e, int) {
      for (int64_t i = b; i < e; ++i) {
        const VertexHandle v(static_cast<int>(start + i));
        far[static_cast<size_t>(i)] =
            !other.status(v).deleted() && !other.is_isolated(v) && !within(other.point(v));
      }
    });
    for (int64_t i = 0; i < n && out.size() < limit; ++i)
      if (far[static_cast<size_t>(i)]) out.push_back(other.point(VertexHandle(static_cast<int>(start + i))));
  }
  return out;
}

std::array<long, 3> MeshDistance::cell(const Vec3& p) const {
  return {static_cast<long>(std::floor(p[0] / cell_)), static_cast<long>(std::floor(p[1] / cell_)),
          static_cast<long>(std::floor(p[2] / cell_))};
}

}  // namespace remesh::quality

#include "core/mesh/validate.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_map>
#include <utility>

#include "core/util/disjoint_sets.h"
#include "core/util/errors.h"
#include "core/util/format.h"

namespace remesh {
namespace {

std::string str(int i) { return std::to_string(i); }

// Collects issues into a report, storing at most max_issues.
class Collector {
 public:
  Collector(ValidationReport& r, size_t max_issues) : r_(r), max_(max_issues) {}
  void add(IssueKind kind, int element, std::string message, int other = -1) {
    ++r_.n_issues;
    ++r_.count_by_kind[static_cast<size_t>(kind)];
    (is_error(kind) ? r_.n_errors : r_.n_warnings)++;
    if (r_.issues.size() < max_) r_.issues.push_back({kind, element, std::move(message), other});
  }

 private:
  ValidationReport& r_;
  size_t max_;
};

bool is_degenerate_area(const Vec3& a, const Vec3& b, const Vec3& c, double rel) {
  const double n = (b - a).cross(c - a).norm();
  const double l2 = std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
  return n <= rel * l2;
}

std::string point_str(const Vec3& p) {
  std::string s(1, '(');
  for (int i = 0; i < 3; ++i) s.append(i ? ", " : "").append(decimal_17g(p[i]));
  return s += ')';
}

std::string face_str(int f, const std::array<int, 3>& t) {
  return "face " + str(f) + " (" + str(t[0]) + ", " + str(t[1]) + ", " + str(t[2]) + ")";
}

}  // namespace

const char* to_string(IssueKind kind) {
  switch (kind) {
    case IssueKind::kNonFiniteCoordinate:
      return "non-finite coordinate";
    case IssueKind::kIndexOutOfRange:
      return "index out of range";
    case IssueKind::kDegenerateFace:
      return "degenerate face";
    case IssueKind::kDuplicateFace:
      return "duplicate face";
    case IssueKind::kNonManifoldEdge:
      return "non-manifold edge";
    case IssueKind::kNonManifoldVertex:
      return "non-manifold vertex";
    case IssueKind::kInconsistentOrientation:
      return "inconsistent orientation";
    case IssueKind::kIsolatedVertex:
      return "isolated vertex";
  }
  return "unknown";
}

bool is_error(IssueKind kind) { return kind != IssueKind::kIsolatedVertex; }

std::string ValidationReport::summary() const {
  std::string s = "V=" + str(n_vertices) + " F=" + str(n_faces) + " E=" + str(n_edges) +
                  " chi=" + str(euler_characteristic) + " components=" + str(n_components) +
                  " boundary loops=" + str(n_boundary_loops) + (closed ? " closed" : " open") +
                  ", " + std::to_string(n_errors) + " errors, " + std::to_string(n_warnings) +
                  " warnings";
  for (size_t k = 0; k < count_by_kind.size(); ++k)
    if (count_by_kind[k] > 0)
      s += "; " + std::to_string(count_by_kind[k]) + " " + to_string(static_cast<IssueKind>(k));
  return s;
}

ValidationReport validate_soup(const std::vector<Vec3>& points,
                               const std::vector<std::array<int, 3>>& faces,
                               const ValidateOptions& options) {
  ValidationReport r;
  Collector out(r, options.max_issues);
  const int nv = static_cast<int>(points.size());
  r.n_vertices = nv;
  std::vector<bool> finite(points.size());
  for (int v = 0; v < nv; ++v) {
    finite[v] = points[v].allFinite();
    if (!finite[v])
      out.add(IssueKind::kNonFiniteCoordinate, v,
              "vertex " + str(v) + ": non-finite coordinate " + point_str(points[v]));
  }

  // Per-face checks; `good` = faces used for the topology.
  std::vector<bool> referenced(points.size(), false);
  std::vector<int> good;
  good.reserve(faces.size());
  std::unordered_map<uint64_t, int> first_with_set;
  const auto n64 = static_cast<uint64_t>(std::max(nv, 1));
  for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
    const auto& t = faces[f];
    const auto out_of_range =
        std::find_if(t.begin(), t.end(), [nv](int i) { return i < 0 || i >= nv; });
    if (out_of_range != t.end()) {
      out.add(IssueKind::kIndexOutOfRange, f,
              face_str(f, t) + ": vertex index " + str(*out_of_range) + " out of range [0, " +
                  str(nv) + ")",
              *out_of_range);
      continue;
    }
    for (int i : t) referenced[i] = true;
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) {
      const int rep = t[0] == t[1] || t[0] == t[2] ? t[0] : t[1];
      out.add(IssueKind::kDegenerateFace, f,
              face_str(f, t) + ": repeated vertex index " + str(rep));
      continue;
    }
    auto s = t;
    std::sort(s.begin(), s.end());
    const uint64_t key = (static_cast<uint64_t>(s[0]) * n64 + static_cast<uint64_t>(s[1])) * n64 +
                         static_cast<uint64_t>(s[2]);
    const auto [it, inserted] = first_with_set.try_emplace(key, f);
    if (!inserted) {
      out.add(IssueKind::kDuplicateFace, f,
              face_str(f, t) + ": same vertices as face " + str(it->second), it->second);
      continue;
    }
    if (finite[t[0]] && finite[t[1]] && finite[t[2]] &&
        is_degenerate_area(points[t[0]], points[t[1]], points[t[2]], options.min_relative_area))
      out.add(IssueKind::kDegenerateFace, f, face_str(f, t) + ": zero area");
    good.push_back(f);
  }
  r.n_faces = static_cast<int>(good.size());

  // Edges: (key, face, forward) records sorted by key.
  struct HalfEdge {
    uint64_t key;
    int face;
    bool forward;  // traversed from the smaller to the larger index
  };
  std::vector<HalfEdge> hes;
  hes.reserve(3 * good.size());
  for (int f : good)
    for (int e = 0; e < 3; ++e) {
      const int a = faces[f][e], b = faces[f][(e + 1) % 3];
      hes.push_back(
          {static_cast<uint64_t>(std::min(a, b)) * n64 + static_cast<uint64_t>(std::max(a, b)), f,
           a < b});
    }
  std::sort(hes.begin(), hes.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  });
  DisjointSets boundary(points.size());
  std::vector<bool> on_boundary(points.size(), false);
  for (size_t i = 0; i < hes.size();) {
    size_t j = i;
    while (j < hes.size() && hes[j].key == hes[i].key) ++j;
    const int a = static_cast<int>(hes[i].key / n64), b = static_cast<int>(hes[i].key % n64);
    ++r.n_edges;
    const size_t k = j - i;
    if (k == 1) {
      ++r.n_boundary_edges;
      boundary.unite(a, b);
      on_boundary[a] = on_boundary[b] = true;
    } else if (k == 2 && hes[i].forward == hes[i + 1].forward) {
      out.add(IssueKind::kInconsistentOrientation, hes[i].face,
              "faces " + str(hes[i].face) + " and " + str(hes[i + 1].face) + " traverse edge (" +
                  str(hes[i].forward ? a : b) + ", " + str(hes[i].forward ? b : a) +
                  ") in the same direction",
              hes[i + 1].face);
    } else if (k > 2) {
      std::string list;
      for (size_t m = i; m < j && m < i + 6; ++m) list += (m == i ? "" : ", ") + str(hes[m].face);
      if (k > 6) list += ", ...";
      out.add(IssueKind::kNonManifoldEdge, a,
              "edge (" + str(a) + ", " + str(b) + ") is shared by " + std::to_string(k) +
                  " faces (" + list + ")",
              b);
    }
    i = j;
  }

  // Vertex fans: the incident faces must be one edge-connected fan.
  std::vector<int> start(points.size() + 1, 0);
  for (int f : good)
    for (int i : faces[f]) ++start[i + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<int> incident(start.back());
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (int f : good)
      for (int i : faces[f]) incident[fill[i]++] = f;
  }
  std::vector<std::pair<int, int>> link;  // (other vertex, local face index)
  for (int v = 0; v < nv; ++v) {
    const int d = start[v + 1] - start[v];
    if (d <= 1) continue;
    link.clear();
    for (int l = 0; l < d; ++l)
      for (int i : faces[incident[start[v] + l]])
        if (i != v) link.emplace_back(i, l);
    std::sort(link.begin(), link.end());
    DisjointSets fan(static_cast<size_t>(d));
    for (size_t m = 1; m < link.size(); ++m)
      if (link[m].first == link[m - 1].first) fan.unite(link[m].second, link[m - 1].second);
    int n_fans = 0;
    for (int l = 0; l < d; ++l) n_fans += fan.find(l) == l;
    if (n_fans > 1)
      out.add(IssueKind::kNonManifoldVertex, v,
              "vertex " + str(v) + ": its " + str(d) + " faces form " + str(n_fans) +
                  " separate fans (pinched surface)");
  }

  int n_used = 0;
  DisjointSets comp(points.size());
  for (int f : good) {
    comp.unite(faces[f][0], faces[f][1]);
    comp.unite(faces[f][0], faces[f][2]);
  }
  for (int v = 0; v < nv; ++v) {
    if (start[v + 1] > start[v]) {
      ++n_used;
      r.n_components += comp.find(v) == v;
    }
    if (on_boundary[v]) r.n_boundary_loops += boundary.find(v) == v;
    if (!referenced[v])
      out.add(IssueKind::kIsolatedVertex, v, "vertex " + str(v) + ": not used by any face");
  }
  r.euler_characteristic = n_used - r.n_edges + r.n_faces;
  r.closed = r.n_faces > 0 && r.n_boundary_edges == 0;
  return r;
}

ValidationReport validate(const TriMesh& mesh, const ValidateOptions& options) {
  ValidationReport r;
  Collector out(r, options.max_issues);
  int n_used = 0;
  for (auto v : mesh.vertices()) {
    ++r.n_vertices;
    const int i = v.idx();
    if (!mesh.point(v).allFinite())
      out.add(IssueKind::kNonFiniteCoordinate, i,
              "vertex " + str(i) + ": non-finite coordinate " + point_str(mesh.point(v)));
    if (mesh.is_isolated(v)) {
      out.add(IssueKind::kIsolatedVertex, i, "vertex " + str(i) + ": not used by any face");
      continue;
    }
    ++n_used;
    if (!mesh.is_manifold(v))
      out.add(IssueKind::kNonManifoldVertex, i,
              "vertex " + str(i) + ": its faces form several separate fans (pinched surface)");
  }
  for (auto f : mesh.faces()) {
    ++r.n_faces;
    std::array<Vec3, 3> p;
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : mesh.fv_range(f)) {
      t[k] = v.idx();
      p[k++] = mesh.point(v);
    }
    if (p[0].allFinite() && p[1].allFinite() && p[2].allFinite() &&
        is_degenerate_area(p[0], p[1], p[2], options.min_relative_area))
      out.add(IssueKind::kDegenerateFace, f.idx(), face_str(f.idx(), t) + ": zero area");
  }
  for (auto e : mesh.edges()) {
    ++r.n_edges;
    r.n_boundary_edges += mesh.is_boundary(e);
  }
  // Boundary loops: follow next_halfedge along boundary halfedges.
  std::vector<bool> seen(mesh.n_halfedges(), false);
  for (auto h : mesh.halfedges()) {
    if (!mesh.is_boundary(h) || seen[h.idx()]) continue;
    ++r.n_boundary_loops;
    for (auto g = h; !seen[g.idx()]; g = mesh.next_halfedge_handle(g)) seen[g.idx()] = true;
  }
  // Components: flood fill over faces.
  std::vector<bool> done(mesh.n_faces(), false);
  std::vector<FaceHandle> stack;
  for (auto f : mesh.faces()) {
    if (done[f.idx()]) continue;
    ++r.n_components;
    done[f.idx()] = true;
    stack.assign(1, f);
    while (!stack.empty()) {
      const FaceHandle g = stack.back();
      stack.pop_back();
      for (auto n : mesh.ff_range(g))
        if (!done[n.idx()]) {
          done[n.idx()] = true;
          stack.push_back(n);
        }
    }
  }
  r.euler_characteristic = n_used - r.n_edges + r.n_faces;
  r.closed = r.n_faces > 0 && r.n_boundary_edges == 0;
  return r;
}

void require_valid(const ValidationReport& report) {
  if (report.ok()) return;
  const Issue* first = nullptr;
  for (const auto& i : report.issues)
    if (is_error(i.kind)) {
      first = &i;
      break;
    }
  std::string msg = first ? first->message : std::string("invalid mesh");
  msg += " (" + std::to_string(report.n_issues) + " issue" + (report.n_issues == 1 ? "" : "s") +
         " in total: " + std::to_string(report.n_errors) + " errors, " +
         std::to_string(report.n_warnings) + " warnings)";
  const bool topo = first && (first->kind == IssueKind::kNonManifoldEdge ||
                              first->kind == IssueKind::kNonManifoldVertex ||
                              first->kind == IssueKind::kInconsistentOrientation);
  if (topo) throw TopologyError(msg);
  throw InvalidInput(msg);
}

void require_valid(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& faces) {
  require_valid(validate_soup(points, faces));
}

void require_valid(const TriMesh& mesh) { require_valid(validate(mesh)); }

}  // namespace remesh

#include "core/mesh/repair.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>
#include <unordered_set>

#include "core/mesh/position_key.h"
#include "core/util/disjoint_sets.h"

namespace remesh {
namespace {

using Tri = std::array<int, 3>;

struct TriHash {
  size_t operator()(const Tri& t) const {
    return (static_cast<size_t>(t[0]) * 73856093u) ^ (static_cast<size_t>(t[1]) * 19349663u) ^
           (static_cast<size_t>(t[2]) * 83492791u);
  }
};

/// Merges vertices at exactly equal positions into the first; @return vertices merged that
/// some face references.
int64_t weld(const std::vector<Vec3>& points, std::vector<Tri>& faces) {
  std::unordered_map<PositionKey, int, PositionKeyHash> first;
  first.reserve(points.size());
  std::vector<int> rep(points.size());
  for (size_t v = 0; v < points.size(); ++v)
    rep[v] = first.try_emplace(PositionKey(points[v]), static_cast<int>(v)).first->second;
  std::vector<char> counted(points.size(), 0);
  int64_t welded = 0;
  for (auto& t : faces)
    for (int& i : t) {
      const int r = rep[static_cast<size_t>(i)];
      if (r != i && !counted[static_cast<size_t>(i)]) {
        counted[static_cast<size_t>(i)] = 1;
        ++welded;
      }
      i = r;
    }
  return welded;
}

/// Drops faces with a repeated vertex or exactly zero area, then exact duplicates (the same
/// vertex set in any order; the first is kept).
void drop_degenerate_and_duplicates(const std::vector<Vec3>& points, std::vector<Tri>& faces,
                                    RepairReport& r) {
  std::unordered_set<Tri, TriHash> seen;
  seen.reserve(faces.size());
  size_t out = 0;
  for (const Tri& t : faces) {
    const Vec3& a = points[static_cast<size_t>(t[0])];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
        (points[static_cast<size_t>(t[1])] - a)
                .cross(points[static_cast<size_t>(t[2])] - a)
                .squaredNorm() == 0) {
      ++r.degenerate_faces_removed;
      continue;
    }
    Tri key = t;
    std::sort(key.begin(), key.end());
    if (!seen.insert(key).second) {
      ++r.duplicate_faces_removed;
      continue;
    }
    faces[out++] = t;
  }
  faces.resize(out);
}

/// Pairs the half-edges (3 f + k: corner k -> k+1 of face f) of each undirected edge:
/// two faces pair; more than two are sorted around the edge and each face that runs lo -> hi
/// pairs with its predecessor when that one runs hi -> lo (the wedge between them is the
/// solid side of both), so the edge is cut into manifold sheets. @return mate per half-edge;
/// `crowded` marks the half-edges of the edges with more than two faces.
std::vector<int> pair_half_edges(const std::vector<Vec3>& points, const std::vector<Tri>& faces,
                                 std::vector<char>& crowded, RepairReport& r) {
  struct Entry {
    int lo, hi, h;
  };
  const size_t nh = 3 * faces.size();
  std::vector<Entry> e(nh);
  for (size_t h = 0; h < nh; ++h) {
    const int a = faces[h / 3][h % 3], b = faces[h / 3][(h % 3 + 1) % 3];
    e[h] = {std::min(a, b), std::max(a, b), static_cast<int>(h)};
  }
  std::sort(e.begin(), e.end(), [](const Entry& x, const Entry& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.h < y.h;
  });
  std::vector<int> mate(nh, -1);
  crowded.assign(nh, 0);
  std::vector<std::pair<double, int>> around;
  for (size_t i = 0; i < nh;) {
    size_t j = i;
    while (j < nh && e[j].lo == e[i].lo && e[j].hi == e[i].hi) ++j;
    const size_t k = j - i;
    if (k == 2) {
      mate[static_cast<size_t>(e[i].h)] = e[i + 1].h;
      mate[static_cast<size_t>(e[i + 1].h)] = e[i].h;
    } else if (k > 2) {
      ++r.non_manifold_edges_split;
      for (size_t m = i; m < j; ++m) crowded[static_cast<size_t>(e[m].h)] = 1;
      const Vec3& pa = points[static_cast<size_t>(e[i].lo)];
      const Vec3 axis = (points[static_cast<size_t>(e[i].hi)] - pa).normalized();
      auto off_axis = [&](int h) {
        const Vec3 d = points[static_cast<size_t>(faces[h / 3][(h % 3 + 2) % 3])] - pa;
        return Vec3(d - axis * d.dot(axis));
      };
      const Vec3 u = off_axis(e[i].h).normalized();
      const Vec3 w = axis.cross(u);
      around.clear();
      for (size_t m = i; m < j; ++m) {
        const Vec3 d = off_axis(e[m].h);
        around.emplace_back(std::atan2(d.dot(w), d.dot(u)), e[m].h);
      }
      std::sort(around.begin(), around.end());
      auto forward = [&](int h) { return faces[h / 3][h % 3] == e[i].lo; };
      for (size_t m = 0; m < k; ++m) {
        const int h = around[m].second;
        const int g = around[(m + k - 1) % k].second;
        if (forward(h) && !forward(g) && mate[static_cast<size_t>(h)] < 0 &&
            mate[static_cast<size_t>(g)] < 0) {
          mate[static_cast<size_t>(h)] = g;
          mate[static_cast<size_t>(g)] = h;
        }
      }
    }
    i = j;
  }
  return mate;
}

/// Chooses a flip per face so that paired half-edges run in opposite directions (cutting the
/// pairs no orientation satisfies), keeps each component's majority orientation, and turns
/// closed components outward. @return flip per face.
std::vector<char> orient(const std::vector<Vec3>& points, const std::vector<Tri>& faces,
                         std::vector<int>& mate, const RepairOptions& options, RepairReport& r) {
  const size_t nf = faces.size();
  std::vector<char> flip(nf, 0), decided(nf, 0);
  std::vector<int> component, stack;
  for (size_t seed = 0; seed < nf; ++seed) {
    if (decided[seed]) continue;
    component.clear();
    stack.assign(1, static_cast<int>(seed));
    decided[seed] = 1;
    bool closed = true;
    while (!stack.empty()) {
      const auto f = static_cast<size_t>(stack.back());
      stack.pop_back();
      component.push_back(static_cast<int>(f));
      for (size_t k = 0; k < 3; ++k) {
        const size_t h = 3 * f + k;
        const int m = mate[h];
        if (m < 0) {
          closed = false;
          continue;
        }
        const auto g = static_cast<size_t>(m / 3);
        const bool same_dir = faces[f][k] == faces[g][static_cast<size_t>(m % 3)];
        const char want = static_cast<char>(flip[f] ^ static_cast<char>(same_dir));
        if (!decided[g]) {
          decided[g] = 1;
          flip[g] = want;
          stack.push_back(static_cast<int>(g));
        } else if (flip[g] != want) {
          mate[h] = -1;
          mate[static_cast<size_t>(m)] = -1;
          ++r.non_orientable_cuts;
          closed = false;
        }
      }
    }
    size_t flipped = 0;
    for (int f : component) flipped += flip[static_cast<size_t>(f)];
    bool invert = 2 * flipped > component.size();
    if (closed && options.orient_outward) {
      double volume = 0;
      for (int f : component) {
        const Tri& t = faces[static_cast<size_t>(f)];
        const Vec3& a = points[static_cast<size_t>(t[0])];
        const double v = a.dot(points[static_cast<size_t>(t[1])].cross(
            points[static_cast<size_t>(t[2])]));
        volume += flip[static_cast<size_t>(f)] ? -v : v;
      }
      const bool inward = invert ? volume > 0 : volume < 0;
      if (inward) ++r.components_turned_outward;
      invert = invert != inward;
    }
    if (invert)
      for (int f : component) flip[static_cast<size_t>(f)] ^= 1;
  }
  return flip;
}

/// The fans: corners (3 f + k) of one vertex joined across paired edges. @return the vertex
/// of each corner's fan: the first fan of a vertex (in corner order) keeps its index, every
/// further fan gets a new index from n_points on.
std::vector<int> fan_vertices(const std::vector<Tri>& faces, const std::vector<int>& mate,
                              size_t n_points) {
  DisjointSets fans(3 * faces.size());
  const auto corner_of = [&](size_t face, int v) {
    const Tri& t = faces[face];
    return static_cast<int>(3 * face + static_cast<size_t>(t[0] == v ? 0 : t[1] == v ? 1 : 2));
  };
  for (size_t h = 0; h < mate.size(); ++h) {
    const int m = mate[h];
    if (m < 0 || static_cast<size_t>(m) < h) continue;
    const size_t f = h / 3, k = h % 3, g = static_cast<size_t>(m / 3);
    const int a = faces[f][k], b = faces[f][(k + 1) % 3];
    fans.unite(static_cast<int>(3 * f + k), corner_of(g, a));
    fans.unite(static_cast<int>(3 * f + (k + 1) % 3), corner_of(g, b));
  }
  std::vector<int> fan_vertex(3 * faces.size(), -1), corner_vertex(3 * faces.size());
  std::vector<char> taken(n_points, 0);
  int next = static_cast<int>(n_points);
  for (size_t c = 0; c < 3 * faces.size(); ++c) {
    const auto root = static_cast<size_t>(fans.find(static_cast<int>(c)));
    if (fan_vertex[root] < 0) {
      const int v = faces[c / 3][c % 3];
      fan_vertex[root] = taken[static_cast<size_t>(v)] ? next++ : v;
      taken[static_cast<size_t>(v)] = 1;
    }
    corner_vertex[c] = fan_vertex[root];
  }
  return corner_vertex;
}

/// Splitting every vertex into its fans can leave an edge of more faces than its pair: where
/// pair_half_edges, going by the wedges around a non-manifold edge, paired a face of one sheet
/// with a face of another while the faces of the first sheet also meet around both ends of
/// the edge (a flap hanging from an edge of an open sheet, a fin inside the wedge of a closed
/// surface), the split gives those faces the same two vertices again, and they cannot be one
/// 2-manifold (mesh_from_repaired_soup would have to detach one, opening the fans of its
/// corners). @return the half-edges of each such edge (corner_vertex: the vertex of every
/// corner's fan, from fan_vertices).
std::vector<std::vector<size_t>> shared_edges(const std::vector<int>& mate,
                                              const std::vector<char>& crowded,
                                              const std::vector<int>& corner_vertex) {
  const size_t nh = mate.size();
  std::vector<std::vector<size_t>> out;
  // Only an unpaired half-edge or one of a crowded edge can share its edge with another pair.
  std::vector<size_t> candidates;
  for (size_t h = 0; h < nh; ++h)
    if (mate[h] < 0 || crowded[h]) candidates.push_back(h);
  if (candidates.empty()) return out;
  const auto to = [&](size_t h) { return corner_vertex[3 * (h / 3) + (h % 3 + 1) % 3]; };
  // Corners by vertex.
  const size_t nv =
      static_cast<size_t>(*std::max_element(corner_vertex.begin(), corner_vertex.end())) + 1;
  std::vector<size_t> start(nv + 1, 0), corners(nh);
  for (size_t c = 0; c < nh; ++c) ++start[static_cast<size_t>(corner_vertex[c]) + 1];
  for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  {
    std::vector<size_t> fill(start.begin(), start.end() - 1);
    for (size_t c = 0; c < nh; ++c) corners[fill[static_cast<size_t>(corner_vertex[c])]++] = c;
  }
  std::vector<char> seen(nh, 0);
  std::vector<size_t> group;
  for (const size_t h : candidates) {
    if (seen[h]) continue;
    const int lo = std::min(corner_vertex[h], to(h)), hi = std::max(corner_vertex[h], to(h));
    // The half-edges between lo and hi: at each corner of lo, the one leaving and the one
    // entering it.
    group.clear();
    for (size_t i = start[static_cast<size_t>(lo)]; i < start[static_cast<size_t>(lo) + 1]; ++i) {
      const size_t c = corners[i];
      const size_t in = 3 * (c / 3) + (c % 3 + 2) % 3;
      if (to(c) == hi) group.push_back(c);
      if (corner_vertex[in] == hi) group.push_back(in);
    }
    for (const size_t x : group) seen[x] = 1;
    if (group.size() > 2 || (group.size() == 2 && mate[group[0]] != static_cast<int>(group[1])))
      out.push_back(group);
  }
  return out;
}

/// Pairs the faces of each shared edge again: its pairings are undone and two faces that
/// traverse it in opposite directions (after `flip`) pair where they meet around both of its
/// ends anyway (a closed surface with a fin inside its wedge stays closed, the fin separates).
void pair_again(const std::vector<Tri>& faces, size_t n_points, const std::vector<char>& flip,
                const std::vector<std::vector<size_t>>& shared, std::vector<int>& mate) {
  for (const auto& group : shared)
    for (const size_t x : group)
      if (mate[x] >= 0) {
        mate[static_cast<size_t>(mate[x])] = -1;
        mate[x] = -1;
      }
  const std::vector<int> cv = fan_vertices(faces, mate, n_points);
  const auto ends = [&](size_t h) {
    const int a = cv[h], b = cv[3 * (h / 3) + (h % 3 + 1) % 3];
    return std::pair(std::min(a, b), std::max(a, b));
  };
  const auto forward = [&](size_t h) {
    const Tri& t = faces[h / 3];
    return (t[h % 3] < t[(h % 3 + 1) % 3]) != (flip[h / 3] != 0);
  };
  for (const auto& group : shared)
    for (size_t i = 0; i < group.size(); ++i) {
      const size_t x = group[i];
      for (size_t j = i + 1; j < group.size() && mate[x] < 0; ++j) {
        const size_t y = group[j];
        if (mate[y] < 0 && forward(x) != forward(y) && ends(x) == ends(y)) {
          mate[x] = static_cast<int>(y);
          mate[y] = static_cast<int>(x);
        }
      }
    }
}

}  // namespace

int64_t RepairReport::actions() const {
  return vertices_welded + degenerate_faces_removed + duplicate_faces_removed +
         faces_reoriented + non_manifold_edges_split + non_orientable_cuts +
         pinched_vertices_split + faces_detached + unreferenced_vertices_removed;
}

std::vector<std::string> RepairReport::describe() const {
  std::vector<std::string> out;
  auto add = [&](int64_t n, const std::string& what) {
    if (n > 0) out.push_back("repair: " + std::to_string(n) + " " + what);
  };
  add(vertices_welded, "coincident vertices welded");
  add(degenerate_faces_removed, "degenerate faces removed (repeated vertex or zero area)");
  add(duplicate_faces_removed, "duplicated faces removed");
  add(faces_reoriented, "faces reoriented for a consistent orientation (" +
                            std::to_string(components_turned_outward) +
                            " closed components turned outward)");
  add(non_manifold_edges_split, "non-manifold edges split into manifold sheets");
  add(non_orientable_cuts, "edges cut where no orientation fits both faces");
  add(pinched_vertices_split, "pinched vertices split into one vertex per fan (+" +
                                  std::to_string(vertices_added) + " vertices)");
  add(faces_detached, "faces detached (given their own vertices)");
  add(unreferenced_vertices_removed, "unreferenced vertices dropped");
  return out;
}

RepairReport& RepairReport::operator+=(const RepairReport& o) {
  vertices_welded += o.vertices_welded;
  degenerate_faces_removed += o.degenerate_faces_removed;
  duplicate_faces_removed += o.duplicate_faces_removed;
  faces_reoriented += o.faces_reoriented;
  components_turned_outward += o.components_turned_outward;
  non_manifold_edges_split += o.non_manifold_edges_split;
  non_orientable_cuts += o.non_orientable_cuts;
  pinched_vertices_split += o.pinched_vertices_split;
  vertices_added += o.vertices_added;
  faces_detached += o.faces_detached;
  unreferenced_vertices_removed += o.unreferenced_vertices_removed;
  return *this;
}

RepairReport repair_soup(std::vector<Vec3>& points, std::vector<Tri>& faces,
                         const RepairOptions& options) {
  RepairReport r;
  if (options.weld) r.vertices_welded = weld(points, faces);
  drop_degenerate_and_duplicates(points, faces, r);
  std::vector<char> crowded;
  std::vector<int> mate = pair_half_edges(points, faces, crowded, r);
  const std::vector<char> flip = orient(points, faces, mate, options, r);

  // One vertex per fan. Where that leaves faces of a non-manifold edge on the same two
  // vertices again, they are paired anew among themselves (pair_again); then every vertex is
  // one fan and every edge of the result has at most its one pair: faces on one edge and in
  // one fan at its end are the two ends of that fan (a face has two edges there, each with at
  // most one mate), and a consistently oriented fan traverses the edge both ways.
  std::vector<int> corner_vertex = fan_vertices(faces, mate, points.size());
  if (const auto shared = shared_edges(mate, crowded, corner_vertex); !shared.empty()) {
    pair_again(faces, points.size(), flip, shared, mate);
    corner_vertex = fan_vertices(faces, mate, points.size());
  }
  const size_t n_old = points.size();
  std::vector<char> pinched(n_old, 0);
  for (size_t c = 0; c < corner_vertex.size(); ++c) {
    const auto w = static_cast<size_t>(corner_vertex[c]);
    if (w < n_old) continue;
    const int v = faces[c / 3][c % 3];
    if (w >= points.size()) {  // copies are numbered in corner order
      points.resize(w + 1);
      points[w] = points[static_cast<size_t>(v)];
      ++r.vertices_added;
    }
    if (!pinched[static_cast<size_t>(v)]) ++r.pinched_vertices_split;
    pinched[static_cast<size_t>(v)] = 1;
  }
  for (size_t f = 0; f < faces.size(); ++f) {
    Tri t;
    for (size_t k = 0; k < 3; ++k) t[k] = corner_vertex[3 * f + k];
    if (flip[f]) {
      std::swap(t[1], t[2]);
      ++r.faces_reoriented;
    }
    faces[f] = t;
  }

  // Unreferenced vertices (never referenced, or merged by welding) go; order is kept.
  std::vector<int> index(points.size(), -1);
  for (const Tri& t : faces)
    for (int i : t) index[static_cast<size_t>(i)] = 0;
  int next = 0;
  for (size_t v = 0; v < points.size(); ++v) {
    if (index[v] < 0) continue;
    index[v] = next;
    points[static_cast<size_t>(next++)] = points[v];
  }
  r.unreferenced_vertices_removed =
      static_cast<int64_t>(points.size()) - next - r.vertices_welded;
  points.resize(static_cast<size_t>(next));
  for (Tri& t : faces)
    for (int& i : t) i = index[static_cast<size_t>(i)];
  return r;
}

TriMesh mesh_from_repaired_soup(const std::vector<Vec3>& points, const std::vector<Tri>& faces,
                                RepairReport& report) {
  TriMesh mesh;
  mesh.reserve(points.size(), points.size() + faces.size(), faces.size());
  for (const Vec3& p : points) mesh.add_vertex(p);
  for (const Tri& t : faces) {
    if (mesh.add_face(VertexHandle(t[0]), VertexHandle(t[1]), VertexHandle(t[2])).is_valid())
      continue;
    VertexHandle c[3];
    for (int k = 0; k < 3; ++k) c[k] = mesh.add_vertex(points[static_cast<size_t>(t[k])]);
    mesh.add_face(c[0], c[1], c[2]);
    ++report.faces_detached;
    report.vertices_added += 3;
  }
  return mesh;
}

RepairReport repair_mesh(TriMesh& mesh, const RepairOptions& options) {
  MeshArrays a = mesh_to_arrays(mesh);
  RepairReport r = repair_soup(a.points, a.faces, options);
  if (r.actions() == 0) return r;
  mesh = mesh_from_repaired_soup(a.points, a.faces, r);
  return r;
}

}  // namespace remesh

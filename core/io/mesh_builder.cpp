#include "core/io/mesh_builder.h"

#include <OpenMesh/Core/System/omstream.hh>

#include <algorithm>
#include <limits>
#include <mutex>
#include <unordered_map>

#include "core/mesh/position_key.h"
#include "core/util/errors.h"

namespace remesh::io::detail {

void check_limits(int64_t n_vertices, int64_t n_faces, const DecodeOptions& options,
                  std::string_view format) {
  if (options.max_vertices > 0 && n_vertices > options.max_vertices)
    throw LimitExceeded(std::string(format) + ": " + std::to_string(n_vertices) +
                        " vertices, more than max_vertices = " +
                        std::to_string(options.max_vertices));
  if (options.max_faces > 0 && n_faces > options.max_faces)
    throw LimitExceeded(std::string(format) + ": " + std::to_string(n_faces) +
                        " faces, more than max_faces = " + std::to_string(options.max_faces));
}

namespace {

/// Removes the last n faces added (the mesh keeps them as deleted until garbage collection).
void delete_last_faces(TriMesh& mesh, size_t n) {
  for (size_t j = 0; j < n; ++j)
    mesh.delete_face(FaceHandle(static_cast<int>(mesh.n_faces() - 1 - j)), false);
}

/// Tries fans of polygon p from its corners 1..k-1. @return true when one could be added.
bool refan_polygon(TriMesh& mesh, const Polygons& polys, size_t p) {
  const int* c = polys.corners.data() + polys.offsets[p];
  const size_t k = polys.offsets[p + 1] - polys.offsets[p];
  for (size_t r = 1; r < k; ++r) {
    size_t added = 0;
    for (size_t i = 1; i + 1 < k; ++i) {
      const int a = c[r], b = c[(r + i) % k], d = c[(r + i + 1) % k];
      // A polygon may repeat a corner (not next to itself: the reader refuses that), so
      // another fan can make a triangle with a repeated vertex, which OpenMesh's add_face
      // does not refuse but stops on an assertion (found by openmesh_fuzz): not this fan.
      if (a == b || b == d || a == d) break;
      const auto fh = mesh.add_face(VertexHandle(a), VertexHandle(b), VertexHandle(d));
      if (!fh.is_valid()) break;
      ++added;
    }
    if (added == k - 2) return true;
    delete_last_faces(mesh, added);
  }
  return false;
}

/// Bulk construction of the half-edge structure (what add_face does per face, done for all
/// faces at once: edges paired through per-vertex buckets). @return false, with `mesh` in an
/// unspecified state, on anything unusual (an edge used twice in one direction or by more
/// than two faces, a vertex with several boundary fans or several fans); the caller then
/// builds with add_face, which either manages or names the offending face.
bool build_fast(TriMesh& mesh, size_t nv, const Triangles& tris) {
  const size_t nh = 3 * tris.size();
  if (nh >= static_cast<size_t>(std::numeric_limits<int>::max()) / 2) return false;
  auto from = [&](size_t i) { return tris[i / 3][i % 3]; };
  auto to = [&](size_t i) { return tris[i / 3][(i % 3 + 1) % 3]; };
  // Bucket the half-edges by their smaller vertex; each entry keeps the larger vertex so
  // pairing scans a bucket without touching the triangles again.
  struct Entry {
    int hi;
    int h;
  };
  std::vector<int> start(nv + 1, 0);
  for (size_t i = 0; i < nh; ++i) ++start[static_cast<size_t>(std::min(from(i), to(i))) + 1];
  for (size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<Entry> bucket(nh);
  {
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t i = 0; i < nh; ++i) {
      const int a = from(i), b = to(i);
      bucket[static_cast<size_t>(fill[static_cast<size_t>(std::min(a, b))]++)] = {
          std::max(a, b), static_cast<int>(i)};
    }
  }
  std::vector<int> opp(nh, -1);
  for (size_t v = 0; v < nv; ++v)
    for (int a = start[v]; a < start[v + 1]; ++a) {
      const Entry ea = bucket[static_cast<size_t>(a)];
      for (int b = a + 1; b < start[v + 1]; ++b) {
        const Entry eb = bucket[static_cast<size_t>(b)];
        if (eb.hi != ea.hi) continue;
        const auto i = static_cast<size_t>(ea.h), j = static_cast<size_t>(eb.h);
        if (from(i) == from(j) || opp[i] >= 0 || opp[j] >= 0) return false;
        opp[i] = eb.h;
        opp[j] = ea.h;
      }
    }
  std::vector<Entry>().swap(bucket);
  std::vector<HalfedgeHandle> heh(nh);
  std::vector<HalfedgeHandle> boundary_out(nv);
  std::vector<int> corners_at(nv, 0);
  for (size_t i = 0; i < nh; ++i) {
    ++corners_at[static_cast<size_t>(from(i))];
    if (opp[i] >= 0 && static_cast<size_t>(opp[i]) < i) continue;
    const HalfedgeHandle h = mesh.new_edge(VertexHandle(from(i)), VertexHandle(to(i)));
    heh[i] = h;
    const HalfedgeHandle o = mesh.opposite_halfedge_handle(h);
    if (opp[i] >= 0) {
      heh[static_cast<size_t>(opp[i])] = o;
    } else {  // boundary half-edge to -> from
      auto& out = boundary_out[static_cast<size_t>(to(i))];
      if (out.is_valid()) return false;  // several boundary fans at one vertex
      out = o;
    }
  }
  for (size_t f = 0; f < tris.size(); ++f) {
    const FaceHandle fh = mesh.new_face();
    mesh.set_halfedge_handle(fh, heh[3 * f + 2]);  // as add_face: fv_range starts at corner 0
    for (size_t k = 0; k < 3; ++k) {
      mesh.set_next_halfedge_handle(heh[3 * f + k], heh[3 * f + (k + 1) % 3]);
      mesh.set_face_handle(heh[3 * f + k], fh);
      mesh.set_halfedge_handle(VertexHandle(tris[f][k]), heh[3 * f + k]);
    }
  }
  for (size_t v = 0; v < nv; ++v) {
    const HalfedgeHandle b = boundary_out[v];
    if (!b.is_valid()) continue;
    mesh.set_halfedge_handle(VertexHandle(static_cast<int>(v)), b);
    // b runs v -> x; its successor is the boundary half-edge leaving x.
    const auto x = static_cast<size_t>(mesh.to_vertex_handle(b).idx());
    mesh.set_next_halfedge_handle(b, boundary_out[x]);
  }
  // Every vertex must be one fan: circulating from its half-edge reaches all its faces.
  for (size_t v = 0; v < nv; ++v) {
    if (corners_at[v] == 0) continue;
    const HalfedgeHandle h0 = mesh.halfedge_handle(VertexHandle(static_cast<int>(v)));
    HalfedgeHandle h = h0;
    int faces = 0;
    for (int steps = 0; steps <= corners_at[v] + 1; ++steps) {
      if (!mesh.is_boundary(h)) ++faces;
      h = mesh.next_halfedge_handle(mesh.opposite_halfedge_handle(h));
      if (h == h0 || !h.is_valid()) break;
    }
    if (h != h0 || faces != corners_at[v]) return false;
  }
  return true;
}

/// Refuses indices out of range (naming the face); @return the first face with a repeated
/// index, or triangles.size().
size_t check_indices(size_t n_points, const Triangles& triangles, const WhereFn& where,
                     int index_base) {
  const auto nv = static_cast<int64_t>(n_points);
  size_t repeated = triangles.size();
  for (size_t f = 0; f < triangles.size(); ++f) {
    const auto& t = triangles[f];
    for (int i : t)
      if (i < 0 || i >= nv)
        throw InvalidInput(where(f) + ": vertex index " + std::to_string(int64_t{i} + index_base) +
                           " out of range (" + std::to_string(nv) + " vertices)");
    if (repeated == triangles.size() && (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]))
      repeated = f;
  }
  return repeated;
}

TriMesh build_strict(const std::vector<Vec3>& points, const Triangles& triangles,
                     const WhereFn& where, int index_base, DecodeReport* report,
                     const Polygons* polygons) {
  silence_openmesh();
  const auto face_text = [&](const std::array<int, 3>& t) {
    return " (vertices " + std::to_string(int64_t{t[0]} + index_base) + " " +
           std::to_string(int64_t{t[1]} + index_base) + " " +
           std::to_string(int64_t{t[2]} + index_base) + ")";
  };
  TriMesh mesh;
  mesh.reserve(points.size(), points.size() + triangles.size(), triangles.size());
  for (const auto& p : points) mesh.add_vertex(p);
  std::vector<char> used(points.size(), 0);
  bool refanned = false;
  // All indices valid before any add_face.
  if (const size_t f = check_indices(points.size(), triangles, where, index_base);
      f < triangles.size())
    throw InvalidInput(where(f) + ": degenerate face, repeated vertex index" +
                       face_text(triangles[f]));
  const bool fast = build_fast(mesh, points.size(), triangles);
  if (fast) {
    std::fill(used.begin(), used.end(), 0);
    for (const auto& t : triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
  } else {
    mesh = TriMesh();
    mesh.reserve(points.size(), points.size() + triangles.size(), triangles.size());
    for (const auto& p : points) mesh.add_vertex(p);
  }
  for (size_t f = 0; f < triangles.size() && !fast; ++f) {
    const auto& t = triangles[f];
    const auto fh = mesh.add_face(VertexHandle(t[0]), VertexHandle(t[1]), VertexHandle(t[2]));
    if (!fh.is_valid() && polygons && !polygons->first_triangle.empty()) {
      // Triangle of a polygon? Then undo its fan so far and try the other fans.
      const auto& ft = polygons->first_triangle;
      const auto it = std::upper_bound(ft.begin(), ft.end(), f);
      if (it != ft.begin()) {
        const size_t p = static_cast<size_t>(it - ft.begin()) - 1;
        const size_t k = polygons->offsets[p + 1] - polygons->offsets[p];
        if (f < ft[p] + k - 2) {
          delete_last_faces(mesh, f - ft[p]);
          refanned = true;
          if (refan_polygon(mesh, *polygons, p)) {
            for (size_t j = ft[p]; j < ft[p] + k - 2; ++j)
              for (int i : triangles[j]) used[i] = 1;
            f = ft[p] + k - 3;  // continue after the polygon
            continue;
          }
        }
      }
    }
    if (!fh.is_valid())
      throw TopologyError(where(f) + ": face" + face_text(t) +
                          " cannot be added to a 2-manifold mesh (non-manifold edge or vertex, "
                          "duplicate face or inconsistent orientation)");
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  if (refanned) mesh.garbage_collection();
  if (report) {
    report->faces_read = static_cast<int64_t>(triangles.size());
    report->vertices_read = static_cast<int64_t>(points.size());
    int64_t isolated = 0;
    for (char u : used) isolated += (u == 0);
    report->isolated_vertices = isolated;
  }
  return mesh;
}

/// The repair path: repair_soup on a copy, then the bulk build (or add_face, detaching what
/// still does not fit).
TriMesh build_repaired(const std::vector<Vec3>& points, const Triangles& triangles,
                       DecodeReport* report) {
  std::vector<Vec3> pts = points;
  Triangles tris = triangles;
  RepairReport rep = repair_soup(pts, tris);
  TriMesh mesh;
  mesh.reserve(pts.size(), pts.size() + tris.size(), tris.size());
  for (const auto& p : pts) mesh.add_vertex(p);
  if (!build_fast(mesh, pts.size(), tris)) mesh = mesh_from_repaired_soup(pts, tris, rep);
  if (report) {
    std::vector<char> used(points.size(), 0);
    for (const auto& t : triangles) used[t[0]] = used[t[1]] = used[t[2]] = 1;
    report->faces_read = static_cast<int64_t>(triangles.size());
    report->vertices_read = static_cast<int64_t>(points.size());
    report->isolated_vertices = std::count(used.begin(), used.end(), 0);
    report->repair = rep;
  }
  return mesh;
}

}  // namespace

TriMesh build_mesh(const std::vector<Vec3>& points, const Triangles& triangles,
                   const WhereFn& where, int index_base, DecodeReport* report,
                   const Polygons* polygons, bool repair) {
  if (!repair) return build_strict(points, triangles, where, index_base, report, polygons);
  if (check_indices(points.size(), triangles, where, index_base) == triangles.size()) {
    // A mesh the strict builder takes keeps its polygon re-fanning; what a half-edge mesh can
    // hold but the stages cannot (pinched vertices, inward closed surfaces, ...) is repaired
    // on the mesh.
    try {
      TriMesh mesh = build_strict(points, triangles, where, index_base, report, polygons);
      const RepairReport rep = repair_mesh(mesh);
      if (report) report->repair = rep;
      return mesh;
    } catch (const TopologyError&) {
    }
  }
  return build_repaired(points, triangles, report);
}

void attach_fields(TriMesh& mesh, const VertexFields& fields, const std::vector<Vec3>& points) {
  if (fields.empty()) return;
  bool same = mesh.n_vertices() == points.size();
  for (size_t i = 0; same && i < points.size(); ++i)
    same = mesh.point(VertexHandle(static_cast<int>(i))) == points[i];
  set_vertex_fields(mesh, same ? fields : fields_by_position(fields, points, mesh));
}

std::vector<std::array<int, 3>> face_origins(const TriMesh& mesh, const std::vector<Vec3>& points,
                                             const Triangles& triangles) {
  std::vector<std::array<int, 3>> origins(mesh.n_faces(), {-1, -1, -1});
  bool same = mesh.n_vertices() == points.size() && mesh.n_faces() == triangles.size();
  for (size_t i = 0; same && i < points.size(); ++i)
    same = mesh.point(VertexHandle(static_cast<int>(i))) == points[i];
  for (auto f : mesh.faces()) {
    if (!same) break;
    const auto& t = triangles[static_cast<size_t>(f.idx())];
    auto& o = origins[static_cast<size_t>(f.idx())];
    int i = 0;
    for (auto v : mesh.fv_range(f)) {
      const int c = static_cast<int>(std::find(t.begin(), t.end(), v.idx()) - t.begin());
      if (c == 3) {
        same = false;
        break;
      }
      o[static_cast<size_t>(i++)] = 3 * f.idx() + c;
    }
  }
  if (same) return origins;
  std::fill(origins.begin(), origins.end(), std::array<int, 3>{-1, -1, -1});
  // Corners of the soup by position.
  std::unordered_map<PositionKey, std::vector<int>, PositionKeyHash> at;
  at.reserve(points.size());
  for (size_t t = 0; t < triangles.size(); ++t)
    for (int c = 0; c < 3; ++c)
      at[PositionKey(points[static_cast<size_t>(triangles[t][static_cast<size_t>(c)])])].push_back(
          static_cast<int>(3 * t) + c);
  for (auto f : mesh.faces()) {
    std::array<Vec3, 3> p;
    int i = 0;
    for (auto v : mesh.fv_range(f)) p[static_cast<size_t>(i++)] = mesh.point(v);
    for (size_t k = 0; k < 3; ++k) {
      const auto it = at.find(PositionKey(p[k]));
      if (it == at.end()) continue;
      int best = -1, best_score = -1;
      for (int corner : it->second) {
        const auto& t = triangles[static_cast<size_t>(corner / 3)];
        int score = 0;
        for (size_t j = 0; j < 3; ++j)
          for (int q : t) score += (points[static_cast<size_t>(q)] == p[j]);
        if (score > best_score) {
          best_score = score;
          best = corner;
        }
      }
      origins[static_cast<size_t>(f.idx())][k] = best;
    }
  }
  return origins;
}

void attach_face_data(TriMesh& mesh, const std::vector<Vec3>& points, const Triangles& triangles,
                      const std::vector<Eigen::Vector2d>& corner_uv, const std::vector<int>& group) {
  if (corner_uv.empty() && group.empty()) return;
  const auto origins = face_origins(mesh, points, triangles);
  if (!corner_uv.empty()) {
    std::vector<std::array<Eigen::Vector2d, 3>> uvs(mesh.n_faces());
    for (size_t f = 0; f < uvs.size(); ++f)
      for (size_t i = 0; i < 3; ++i) {
        const int o = origins[f][i];
        uvs[f][i] = o >= 0 ? corner_uv[static_cast<size_t>(o)] : Eigen::Vector2d(0, 0);
      }
    set_corner_uvs(mesh, uvs);
  }
  if (!group.empty()) {
    std::vector<int> g(mesh.n_faces(), -1);
    for (size_t f = 0; f < g.size(); ++f) {
      // The triangle that gave the face the most corners (the first corner's on a tie).
      const auto& o = origins[f];
      int t = -1;
      for (size_t i = 0; i < 3 && t < 0; ++i)
        if (o[i] >= 0 && (o[i] / 3 == o[(i + 1) % 3] / 3 || o[i] / 3 == o[(i + 2) % 3] / 3))
          t = o[i] / 3;
      for (size_t i = 0; i < 3 && t < 0; ++i)
        if (o[i] >= 0) t = o[i] / 3;
      if (t >= 0) g[f] = group[static_cast<size_t>(t)];
    }
    set_face_groups(mesh, g);
  }
}

void require_no_deleted(const TriMesh& mesh) {
  if (!mesh.has_vertex_status() || !mesh.has_face_status()) return;
  for (auto v : mesh.all_vertices())
    if (mesh.status(v).deleted())
      throw InvalidInput("encode: mesh has deleted vertices; call garbage_collection() first");
  for (auto f : mesh.all_faces())
    if (mesh.status(f).deleted())
      throw InvalidInput("encode: mesh has deleted faces; call garbage_collection() first");
}

void silence_openmesh() {
  static std::once_flag once;
  std::call_once(once, [] {
    omlog().disable();
    omout().disable();
    omerr().disable();
  });
}

}  // namespace remesh::io::detail

#include "core/pipeline/attribute_stage.h"

#include <algorithm>
#include <unordered_map>

#include "core/fitting/field_transfer.h"
#include "core/mesh/position_key.h"
#include "core/util/parallel.h"

namespace remesh::pipeline {
namespace {

/// A face by its three corner positions, in any order (sorted).
struct FaceKey {
  std::array<PositionKey, 3> p;
  bool operator==(const FaceKey&) const = default;
};
struct FaceKeyHash {
  size_t operator()(const FaceKey& k) const {
    size_t h = 0;
    for (const auto& q : k.p) hash_combine(h, PositionKeyHash{}(q));
    return h;
  }
};

FaceKey face_key(const TriMesh& m, FaceHandle f) {
  FaceKey k;
  size_t i = 0;
  for (auto v : m.fv_range(f)) k.p[i++] = PositionKey(m.point(v));
  std::sort(k.p.begin(), k.p.end());
  return k;
}

}  // namespace

InputAttributes take_attributes(TriMesh& mesh, bool keep) {
  InputAttributes a;
  if (keep) {
    a.fields = vertex_fields(mesh);
    a.corner_uvs = corner_uvs(mesh);
    a.groups = face_groups(mesh);
    a.library = material_library(mesh);
  }
  drop_vertex_fields(mesh);  // every attribute property
  return a;
}

void remap_after_repair(InputAttributes& a, const TriMesh& before, const TriMesh& mesh) {
  if (!a.fields.empty()) {
    std::vector<Vec3> pts;
    pts.reserve(before.n_vertices());
    for (auto v : before.vertices()) pts.push_back(before.point(v));
    a.fields = fields_by_position(a.fields, pts, mesh);
  }
  if (a.corner_uvs.empty() && a.groups.empty()) return;
  std::unordered_map<FaceKey, int, FaceKeyHash> face_at;
  for (auto f : before.faces()) face_at.emplace(face_key(before, f), f.idx());
  std::vector<std::array<Eigen::Vector2d, 3>> uvs(a.corner_uvs.empty() ? 0 : mesh.n_faces());
  std::vector<int> groups(a.groups.empty() ? 0 : mesh.n_faces(), -1);
  for (auto f : mesh.faces()) {
    const auto fi = static_cast<size_t>(f.idx());
    if (!uvs.empty()) uvs[fi].fill(Eigen::Vector2d::Zero());
    const auto it = face_at.find(face_key(mesh, f));
    if (it == face_at.end()) continue;
    const FaceHandle g(it->second);
    if (!groups.empty()) groups[fi] = a.groups[static_cast<size_t>(g.idx())];
    if (uvs.empty()) continue;
    int i = 0;
    for (auto v : mesh.fv_range(f)) {  // the corner of g at the same position
      int j = 0;
      for (auto w : before.fv_range(g)) {
        if (before.point(w) == mesh.point(v)) {
          uvs[fi][static_cast<size_t>(i)] = a.corner_uvs[static_cast<size_t>(g.idx())][static_cast<size_t>(j)];
          break;
        }
        ++j;
      }
      ++i;
    }
  }
  a.corner_uvs = std::move(uvs);
  a.groups = std::move(groups);
}

std::vector<std::pair<int, int>> attribute_feature_edges(const TriMesh& mesh,
                                                         const InputAttributes& a) {
  return attribute_border_edges(mesh, a.corner_uvs, a.groups);
}

void put_attributes(TriMesh& out, const InputAttributes& a, const fitting::SurfaceFitter& input,
                    int threads) {
  if (!a.fields.empty()) {
    const fitting::FieldTransfer transfer(input, a.fields, threads);
    VertexFields f = transfer.at_vertices(out);
    // 8-bit colours in, 8-bit colours out: each channel to the nearest k / 255, so writers
    // keep the input's colour depth (and 8-bit-only readers take the output).
    if (colors_are_8bit(a.fields))
      for (size_t v = 0; v < f.size(); ++v)
        for (int c = 0; c < 4; ++c) f.row(v)[c] = static_cast<double>(round_to_8bit(f.row(v)[c]));
    set_vertex_fields(out, f);
  }
  if (!a.corner_uvs.empty() || !a.groups.empty()) {
    // The input face under each output face's centroid (the reconstruction's mesh, cut along
    // the features, keeps the input's face indices).
    const TriMesh& cut = input.mesh();
    std::vector<int> under(out.n_faces());
    parallel_for(static_cast<int64_t>(out.n_faces()), threads, [&](int64_t b, int64_t e) {
      for (int64_t i = b; i < e; ++i) {
        Vec3 c = Vec3::Zero();
        for (auto v : out.fv_range(FaceHandle(static_cast<int>(i)))) c += out.point(v) / 3.0;
        under[static_cast<size_t>(i)] = input.locate_global(c).face.idx();
      }
    });
    if (!a.groups.empty()) {
      std::vector<int> g(out.n_faces());
      for (size_t i = 0; i < g.size(); ++i) g[i] = a.groups[static_cast<size_t>(under[i])];
      set_face_groups(out, g);
    }
    if (!a.corner_uvs.empty()) {
      // UVs as a field on the cut mesh: each copy of a vertex its own side's corner value.
      VertexFields uv;
      uv.uv = true;
      uv.values.assign(cut.n_vertices() * 2, 0.0);
      for (auto f : cut.faces()) {
        int i = 0;
        for (auto v : cut.fv_range(f)) {
          const auto& t = a.corner_uvs[static_cast<size_t>(f.idx())][static_cast<size_t>(i++)];
          uv.row(static_cast<size_t>(v.idx()))[0] = t.x();
          uv.row(static_cast<size_t>(v.idx()))[1] = t.y();
        }
      }
      const fitting::FieldTransfer transfer(input, uv, threads, fitting::FieldTransfer::PerCopy{});
      // Each corner located from the input face under its face: on that face's side of a seam.
      std::vector<std::array<Eigen::Vector2d, 3>> uvs(out.n_faces());
      parallel_for(static_cast<int64_t>(out.n_faces()), threads, [&](int64_t b, int64_t e) {
        double r[2];
        for (int64_t i = b; i < e; ++i) {
          const FaceHandle f(static_cast<int>(i));
          const FaceHandle start(under[static_cast<size_t>(i)]);
          int k = 0;
          for (auto v : out.fv_range(f)) {
            transfer.at_from(out.point(v), start, r);
            uvs[static_cast<size_t>(i)][static_cast<size_t>(k++)] = Eigen::Vector2d(r[0], r[1]);
          }
        }
      });
      // The corners of a vertex on one side were located from different faces: values that
      // agree to rounding are made equal, so only true seams remain seams.
      for (auto v : out.vertices()) {
        std::vector<Eigen::Vector2d*> corners;
        for (auto h : out.vih_range(v))
          if (!out.is_boundary(h)) {
            const FaceHandle f = out.face_handle(h);
            int k = 0;
            for (auto w : out.fv_range(f)) {
              if (w == v) break;
              ++k;
            }
            corners.push_back(&uvs[static_cast<size_t>(f.idx())][static_cast<size_t>(k)]);
          }
        for (size_t i = 1; i < corners.size(); ++i)
          for (size_t j = 0; j < i; ++j)
            if ((*corners[i] - *corners[j]).cwiseAbs().maxCoeff() <= 1e-9) {
              *corners[i] = *corners[j];
              break;
            }
      }
      set_corner_uvs(out, uvs);
    }
  }
  if (a.library) set_material_library(out, a.library);
}

}  // namespace remesh::pipeline

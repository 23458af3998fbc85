#include "core/fitting/reconstruction.h"

#include <optional>
#include <utility>
#include <vector>

#include "core/util/errors.h"

namespace remesh::fitting {
namespace {

/// The point of the flat triangle f of `mesh` at barycentrics bary.
Vec3 flat_point(const TriMesh& mesh, FaceHandle f, const Eigen::Vector3d& bary) {
  Vec3 x = Vec3::Zero();
  int i = 0;
  for (VertexHandle v : mesh.fv_range(f)) x += bary[i++] * mesh.point(v);
  return x;
}

/// WALF, faceted or unprojected reconstruction over a fitter of the domain mesh.
class OwnFit final : public Reconstruction {
 public:
  OwnFit(const TriMesh& mesh, const FitOptions& fit, ReconstructionKind kind)
      : fitter_(mesh, fit), kind_(kind) {}
  ReconstructionKind kind() const override { return kind_; }
  const TriMesh& mesh() const override { return fitter_.mesh(); }
  Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const override {
    if (kind_ == ReconstructionKind::walf) return fitter_.evaluate_edge(a, b, t);
    const TriMesh& m = fitter_.mesh();
    return (1.0 - t) * m.point(a) + t * m.point(b);
  }
  Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const override {
    if (kind_ == ReconstructionKind::walf) return fitter_.evaluate(f, bary);
    return flat_point(fitter_.mesh(), f, bary);
  }
  Vec3 project(VertexHandle near, const Vec3& p) const override {
    switch (kind_) {
      case ReconstructionKind::walf: return fitter_.project(near, p);
      case ReconstructionKind::linear: return fitter_.project_linear(near, p);
      default: return p;
    }
  }
  Vec3 normal(VertexHandle v) const override { return fitter_.normal(v); }
  int64_t fallback_count() const override { return fitter_.fallback_count(); }

 private:
  SurfaceFitter fitter_;
  ReconstructionKind kind_;
};

/// Walton–Meek patches of the domain mesh, located (and normals) with a degree-2 fit.
class Walton final : public Reconstruction {
 public:
  Walton(const TriMesh& mesh, WaltonNormals normals)
      : fitter_(std::make_shared<const SurfaceFitter>(mesh, FitOptions{.degree = 2})),
        walton_(fitter_, normals) {}
  ReconstructionKind kind() const override { return ReconstructionKind::walton; }
  const TriMesh& mesh() const override { return fitter_->mesh(); }
  Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const override {
    return walton_.evaluate_edge(a, b, t);
  }
  Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const override {
    return walton_.evaluate(f, bary);
  }
  Vec3 project(VertexHandle near, const Vec3& p) const override { return walton_.project(near, p); }
  Vec3 normal(VertexHandle v) const override { return fitter_->normal(v); }

 private:
  std::shared_ptr<const SurfaceFitter> fitter_;
  WaltonSurface walton_;
};

/// The domain mesh's points mapped onto a fixed reference (§2.4).
class OnReference final : public Reconstruction {
 public:
  OnReference(const TriMesh& mesh, std::shared_ptr<const SurfaceFitter> reference,
              ReconstructionKind kind, bool hints, bool copy_domain)
      : own_(copy_domain ? std::optional<TriMesh>(mesh) : std::nullopt),
        mesh_(own_ ? *own_ : mesh), ref_(std::move(reference)), kind_(kind),
        hint_(hints ? ref_->mesh().n_vertices() : 0) {
    for (size_t i = 0; i < hint_.size(); ++i) hint_[i] = VertexHandle(static_cast<int>(i));
  }
  ReconstructionKind kind() const override { return kind_; }
  const TriMesh& mesh() const override { return mesh_; }
  Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const override {
    const Vec3 x = (1.0 - t) * mesh_.point(a) + t * mesh_.point(b);
    return on_reference(x, ref_->locate_global(x));
  }
  Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const override {
    const Vec3 x = flat_point(mesh_, f, bary);
    return on_reference(x, ref_->locate_global(x));
  }
  Vec3 project(VertexHandle v, const Vec3& p) const override { return on_reference(p, locate(v, p)); }
  // Tangent planes from the reference's fitted normals at the vertex's location, blended with
  // the barycentrics: O(h^d) + O(h^2) accurate where the moved mesh's own area-weighted
  // normals are not (clusters of slivers at lat-long poles).
  Vec3 normal(VertexHandle v) const override {
    const auto loc = locate(v, mesh_.point(v));
    if (!loc.face.is_valid()) return Vec3(0, 0, 1);
    Vec3 n = Vec3::Zero();
    auto it = ref_->mesh().cfv_iter(loc.face);
    for (int i = 0; i < 3; ++i, ++it) n += loc.bary[i] * ref_->normal(*it);
    const double l = n.norm();
    return l > 0 ? Vec3(n / l) : Vec3(0, 0, 1);
  }

 private:
  /// The reference's point at `loc` (p itself when p was not located, or kind none).
  Vec3 on_reference(const Vec3& p, const Location& loc) const {
    if (kind_ == ReconstructionKind::none || !loc.face.is_valid()) return p;
    if (kind_ == ReconstructionKind::walf) return ref_->evaluate(loc.face, loc.bary);
    return flat_point(ref_->mesh(), loc.face, loc.bary);
  }
  /// Parent triangle of p for vertex v: from v's hint, spatially when that fails.
  Location locate(VertexHandle v, const Vec3& p) const {
    const bool hinted = static_cast<size_t>(v.idx()) < hint_.size();
    auto loc = hinted ? ref_->locate(hint_[v.idx()], p) : ref_->locate_global(p);
    // A vertex that drifted beyond the 2-ring of its hint: spatial search.
    if (hinted && loc.fallback) loc = ref_->locate_global(p);
    if (hinted && loc.face.is_valid()) {
      // Remember the corner with the largest barycentric for the next search.
      int k = 0;
      loc.bary.maxCoeff(&k);
      auto it = ref_->mesh().cfv_iter(loc.face);
      for (int i = 0; i < k; ++i) ++it;
      hint_[v.idx()] = *it;
    }
    return loc;
  }

  std::optional<TriMesh> own_;  ///< the copy of the domain mesh (copy_domain)
  const TriMesh& mesh_;          ///< own_, or the caller's mesh
  std::shared_ptr<const SurfaceFitter> ref_;
  ReconstructionKind kind_;
  /// Per domain vertex: where its next search starts (written by queries on that vertex).
  mutable std::vector<VertexHandle> hint_;
};

}  // namespace

std::unique_ptr<Reconstruction> make_reconstruction(const TriMesh& mesh, ReconstructionKind kind,
                                                    const FitOptions& fit) {
  if (kind == ReconstructionKind::walton) return make_walton_reconstruction(mesh, WaltonNormals::mesh);
  return std::make_unique<OwnFit>(mesh, fit, kind);
}

std::unique_ptr<Reconstruction> make_walton_reconstruction(const TriMesh& mesh,
                                                           WaltonNormals normals) {
  return std::make_unique<Walton>(mesh, normals);
}

ReconstructionFactory reconstruction_factory(ReconstructionKind kind, const FitOptions& fit) {
  return [kind, fit](const TriMesh& mesh) { return make_reconstruction(mesh, kind, fit); };
}

std::unique_ptr<Reconstruction> reconstruct(const ReconstructionFactory& factory,
                                            const TriMesh& mesh, FitOptions fit, int threads) {
  if (factory) return factory(mesh);
  fit.threads = threads;
  return make_reconstruction(mesh, ReconstructionKind::walf, fit);
}

ReconstructionFactory reference_reconstruction(std::shared_ptr<const SurfaceFitter> reference,
                                               ReconstructionKind kind, bool hints,
                                               bool copy_domain) {
  if (kind == ReconstructionKind::walton)
    throw InvalidInput("reconstruction walton: no fixed reference (Walton patches are rebuilt)");
  return [reference = std::move(reference), kind, hints, copy_domain](const TriMesh& mesh)
             -> std::unique_ptr<Reconstruction> {
    return std::make_unique<OnReference>(mesh, reference, kind, hints, copy_domain);
  };
}

}  // namespace remesh::fitting

#include "core/adapt/point_placer.h"

#include <string>

#include "core/adapt/walton.h"
#include "core/util/errors.h"

namespace remesh::adapt {
namespace {

class FitterPlacer : public PointPlacer {
 public:
  FitterPlacer(const TriMesh& mesh, int degree, Placement method)
      : fitter_(std::make_shared<const fitting::SurfaceFitter>(
            mesh, fitting::FitOptions{.degree = degree})),
        method_(method) {}
  Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const override {
    if (method_ == Placement::linear) {
      const TriMesh& m = fitter_->mesh();
      return (1.0 - t) * m.point(a) + t * m.point(b);
    }
    return fitter_->evaluate_edge(a, b, t);
  }
  Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const override {
    if (method_ == Placement::linear) {
      const TriMesh& m = fitter_->mesh();
      Vec3 x = Vec3::Zero();
      int i = 0;
      for (VertexHandle v : m.fv_range(f)) x += bary[i++] * m.point(v);
      return x;
    }
    return fitter_->evaluate(f, bary);
  }
  Vec3 project(VertexHandle near, const Vec3& p) const override {
    if (method_ == Placement::linear) return fitter_->project_linear(near, p);
    return fitter_->project(near, p);
  }
  const fitting::SurfaceFitter& fitter() const override { return *fitter_; }
  Placement placement() const override { return method_; }

 protected:
  std::shared_ptr<const fitting::SurfaceFitter> fitter_;
  Placement method_;
};

class WaltonPlacer final : public FitterPlacer {
 public:
  WaltonPlacer(const TriMesh& mesh, WaltonNormals normals)
      : FitterPlacer(mesh, 2, Placement::walton), walton_(fitter_, normals) {}
  Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const override {
    return walton_.evaluate_edge(a, b, t);
  }
  Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const override {
    return walton_.evaluate(f, bary);
  }
  Vec3 project(VertexHandle near, const Vec3& p) const override {
    return walton_.project(near, p);
  }

 private:
  WaltonSurface walton_;
};

// Points on a fixed reconstruction (docs/ALGORITHMS.md §2.4) of another mesh: the straight point
// on the caller's mesh, located spatially on the reference and evaluated there.
class ReferencePlacer final : public PointPlacer {
 public:
  ReferencePlacer(const TriMesh& mesh, std::shared_ptr<const fitting::SurfaceFitter> reference,
                  Placement method)
      : mesh_(mesh), ref_(std::move(reference)), method_(method) {}
  Vec3 edge_point(VertexHandle a, VertexHandle b, double t) const override {
    return on_reference((1.0 - t) * mesh_.point(a) + t * mesh_.point(b));
  }
  Vec3 face_point(FaceHandle f, const Eigen::Vector3d& bary) const override {
    Vec3 x = Vec3::Zero();
    int i = 0;
    for (VertexHandle v : mesh_.fv_range(f)) x += bary[i++] * mesh_.point(v);
    return on_reference(x);
  }
  Vec3 project(VertexHandle, const Vec3& p) const override { return on_reference(p); }
  const fitting::SurfaceFitter& fitter() const override { return *ref_; }
  Placement placement() const override { return method_; }

 private:
  Vec3 on_reference(const Vec3& p) const {
    const auto loc = ref_->locate_global(p);
    if (!loc.face.is_valid()) return p;
    if (method_ != Placement::linear) return ref_->evaluate(loc.face, loc.bary);
    Vec3 q = Vec3::Zero();
    int i = 0;
    for (VertexHandle v : ref_->mesh().fv_range(loc.face)) q += loc.bary[i++] * ref_->mesh().point(v);
    return q;
  }
  TriMesh mesh_;
  std::shared_ptr<const fitting::SurfaceFitter> ref_;
  Placement method_;
};

}  // namespace

Placement parse_placement(std::string_view s) {
  if (s == "walf") return Placement::walf;
  if (s == "linear") return Placement::linear;
  if (s == "walton") return Placement::walton;
  throw InvalidInput("placement: expected walf, linear or walton, got '" + std::string(s) + "'");
}

std::string_view placement_name(Placement p) {
  switch (p) {
    case Placement::walf: return "walf";
    case Placement::linear: return "linear";
    case Placement::walton: return "walton";
  }
  return "?";
}

std::unique_ptr<PointPlacer> make_placer(const TriMesh& reference, Placement method, int degree) {
  if (method == Placement::walton) return make_walton_placer(reference, WaltonNormals::mesh);
  const int d = method == Placement::linear ? 2 : degree;  // linear: the fit only locates
  return std::make_unique<FitterPlacer>(reference, d, method);
}

std::unique_ptr<PointPlacer> make_walton_placer(const TriMesh& reference, WaltonNormals normals) {
  return std::make_unique<WaltonPlacer>(reference, normals);
}

PointPlacerFactory reference_placer_factory(std::shared_ptr<const fitting::SurfaceFitter> reference,
                                            Placement method) {
  if (method == Placement::walton)
    throw InvalidInput("placement walton: no fixed-reference placer (Walton patches are rebuilt)");
  return [reference, method](const TriMesh& mesh) -> std::unique_ptr<PointPlacer> {
    return std::make_unique<ReferencePlacer>(mesh, reference, method);
  };
}

PointPlacerFactory placer_factory(Placement method, int degree) {
  return [method, degree](const TriMesh& mesh) { return make_placer(mesh, method, degree); };
}

}  // namespace remesh::adapt

#include "core/io/gltf_scene.h"

#include <Eigen/Geometry>
#include <cmath>
#include <string>

#include "core/util/errors.h"

namespace remesh::io::detail::gltf {
namespace {

[[noreturn]] void fail(const std::string& what) { throw InvalidInput("glTF: " + what); }

/// `v` must hold `n` finite numbers (or none: then `fallback`).
const std::vector<double>& checked(const std::vector<double>& v, size_t n, const char* name,
                                   int node, const std::vector<double>& fallback) {
  if (v.empty()) return fallback;
  if (v.size() != n)
    fail("node " + std::to_string(node) + ": " + name + " has " + std::to_string(v.size()) +
         " numbers, need " + std::to_string(n));
  for (double x : v)
    if (!std::isfinite(x)) fail("node " + std::to_string(node) + ": " + name + " is not finite");
  return v;
}

/// The node's local transform: its column-major `matrix`, or T * R * S.
Eigen::Matrix4d local_transform(const Node& n, int index) {
  static const std::vector<double> kNone, kZero3{0, 0, 0}, kOne3{1, 1, 1}, kUnitQuat{0, 0, 0, 1};
  if (!n.matrix.empty()) {
    const auto& m = checked(n.matrix, 16, "matrix", index, kNone);
    return Eigen::Map<const Eigen::Matrix4d>(m.data());  // Eigen's default is column-major
  }
  const auto& t = checked(n.translation, 3, "translation", index, kZero3);
  const auto& r = checked(n.rotation, 4, "rotation", index, kUnitQuat);
  const auto& s = checked(n.scale, 3, "scale", index, kOne3);
  Eigen::Matrix4d local = Eigen::Matrix4d::Identity();
  // The rotation of the quaternion as written (glTF requires unit length; the standard
  // formula, as viewers apply it, without renormalizing).
  const Eigen::Quaterniond q(r[3], r[0], r[1], r[2]);
  local.topLeftCorner<3, 3>() =
      q.toRotationMatrix() * Eigen::Vector3d(s[0], s[1], s[2]).asDiagonal();
  local.topRightCorner<3, 1>() = Eigen::Vector3d(t[0], t[1], t[2]);
  return local;
}

class Walker {
 public:
  explicit Walker(const Document& doc) : doc_(doc), state_(doc.nodes.size(), kUnseen) {}

  /// Node `index` (named by `from` when it does not exist) under the transform `parent`.
  void visit(int index, const Eigen::Matrix4d& parent, int depth, const std::string& from) {
    if (index < 0 || static_cast<size_t>(index) >= doc_.nodes.size())
      fail(from + ": node " + std::to_string(index) + " does not exist (" +
           std::to_string(doc_.nodes.size()) + " nodes)");
    auto& state = state_[static_cast<size_t>(index)];
    if (state == kOnPath)
      fail("node " + std::to_string(index) +
           " is its own ancestor (a cycle in the node hierarchy)");
    if (state == kDone)
      fail("node " + std::to_string(index) + " is reached twice (from " + from +
           "): glTF nodes form trees, one parent each");
    if (depth >= kMaxNodeDepth)
      fail("node " + std::to_string(index) + " is " + std::to_string(depth) +
           " levels deep, more than " + std::to_string(kMaxNodeDepth) +
           " (the deepest hierarchy read)");
    state = kOnPath;
    const Node& n = doc_.nodes[static_cast<size_t>(index)];
    const Eigen::Matrix4d world = parent * local_transform(n, index);
    if (n.mesh >= 0 || n.mesh < -1) {
      if (static_cast<size_t>(n.mesh) >= doc_.meshes.size())
        fail("node " + std::to_string(index) + ": mesh " + std::to_string(n.mesh) +
             " does not exist (" + std::to_string(doc_.meshes.size()) + " meshes)");
      instances.push_back({index, n.mesh, world, world.topLeftCorner<3, 3>().determinant() < 0});
    }
    for (int child : n.children) visit(child, world, depth + 1, "node " + std::to_string(index));
    state = kDone;
  }

  std::vector<Instance> instances;

 private:
  enum State : char { kUnseen, kOnPath, kDone };
  const Document& doc_;
  std::vector<State> state_;
};

}  // namespace

std::vector<Instance> scene_instances(const Document& doc) {
  Walker walker(doc);
  const Eigen::Matrix4d identity = Eigen::Matrix4d::Identity();
  if (doc.default_scene != -1 || !doc.scenes.empty()) {
    const int s = doc.default_scene == -1 ? 0 : doc.default_scene;
    if (s < 0 || static_cast<size_t>(s) >= doc.scenes.size())
      fail("scene " + std::to_string(s) + " (the default scene) does not exist (" +
           std::to_string(doc.scenes.size()) + " scenes)");
    for (int root : doc.scenes[static_cast<size_t>(s)].nodes)
      walker.visit(root, identity, 0, "scene " + std::to_string(s));
    return std::move(walker.instances);
  }
  // No scene: the roots, nodes that are no node's child.
  std::vector<char> is_child(doc.nodes.size(), 0);
  for (size_t i = 0; i < doc.nodes.size(); ++i)
    for (int c : doc.nodes[i].children) {
      if (c < 0 || static_cast<size_t>(c) >= doc.nodes.size())
        fail("node " + std::to_string(i) + ": node " + std::to_string(c) + " does not exist (" +
             std::to_string(doc.nodes.size()) + " nodes)");
      is_child[static_cast<size_t>(c)] = 1;
    }
  for (size_t i = 0; i < doc.nodes.size(); ++i)
    if (!is_child[i]) walker.visit(static_cast<int>(i), identity, 0, "the root nodes");
  return std::move(walker.instances);
}

}  // namespace remesh::io::detail::gltf

#pragma once
/// @file gltf_scene.h
/// Internal to core/io: the glTF node hierarchy, flattened into mesh instances with their
/// world transforms.

#include <Eigen/Core>
#include <vector>

#include "core/io/gltf_document.h"

namespace remesh::io::detail::gltf {

/// One node that shows a mesh: mesh `mesh` placed by `world` (parent chain, each node's
/// `matrix` or translation * rotation * scale).
struct Instance {
  int node = -1;
  int mesh = -1;
  Eigen::Matrix4d world = Eigen::Matrix4d::Identity();
  bool mirrored = false;  ///< det < 0: the instance's triangles are clockwise (glTF flips them)
};

/// The deepest node hierarchy read.
inline constexpr int kMaxNodeDepth = 256;

/// Instances of the scene a viewer shows: the default scene (`scene`), else scene 0, else
/// (no scenes) every node that is no node's child. A mesh used by several nodes gives one
/// instance per node.
/// @throws InvalidInput ("glTF: ...") on a missing scene, node or mesh index, a node that is its
///         own ancestor or has two parents (glTF nodes form trees), a hierarchy deeper than
///         kMaxNodeDepth, or a malformed or non-finite matrix, translation, rotation or scale.
std::vector<Instance> scene_instances(const Document& doc);

}  // namespace remesh::io::detail::gltf

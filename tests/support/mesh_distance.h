#pragma once
/// @file mesh_distance.h
/// Test helper: the core's point-to-mesh distances (core/quality/mesh_distance.h), for "the
/// output is within r of the input and the input within r of the output" checks on real meshes.

#include "core/quality/mesh_distance.h"

namespace remesh::test_support {

using quality::closest_on_triangle;
using quality::MeshDistance;

}  // namespace remesh::test_support

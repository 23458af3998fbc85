#pragma once
/// @file gltf_accessors.h
/// Internal to core/io: reading glTF accessors (gltf::Document) into numbers, every byte range
/// checked against its buffer view first (element size, byteStride, byteOffset, count) and
/// sparse substitutions applied. Messages start with `where` (e.g. "glTF: mesh 0 primitive 1
/// POSITION") and name the accessor.

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/gltf_document.h"
#include "core/mesh/tri_mesh.h"

namespace remesh::io::detail::gltf {

/// The accessor `index`, or InvalidInput "<where>: accessor <index> does not exist (<n>
/// accessors)".
const Accessor& accessor_at(const Document& doc, int index, const std::string& where);

/// Positions of a VEC3 accessor: float, or (KHR_mesh_quantization) signed/unsigned byte or
/// short, normalized (dequantized as the glTF specification says: max(c / 127, -1), c / 255,
/// max(c / 32767, -1), c / 65535) or not. Float values must be finite.
/// @param budget elements the caller may still materialize (the accessor's count is taken from
///        it before anything is allocated; LimitExceeded when it does not suffice): accessors
///        may alias one buffer view, and one without a view is all zeros, so counts are not
///        bounded by the input's size.
/// @throws InvalidInput naming where, the accessor and, for a bad value, the element.
std::vector<Vec3> read_positions(const Document& doc, int accessor, const std::string& where,
                                 uint64_t& budget);

/// Values of a SCALAR index accessor (unsigned byte, short or int; not normalized).
/// @throws InvalidInput / LimitExceeded as read_positions.
std::vector<uint32_t> read_indices(const Document& doc, int accessor, const std::string& where,
                                   uint64_t& budget);

/// Values of a vertex attribute accessor of `components` components (VEC2 .. VEC4), one row
/// of `components` numbers an element: float, or (KHR_mesh_quantization, COLOR_0) byte or
/// short, normalized or not, dequantized as positions are. Values must be finite.
/// @throws InvalidInput / LimitExceeded as read_positions.
std::vector<double> read_attribute(const Document& doc, int accessor, const std::string& where,
                                   int components, uint64_t& budget);

/// Applies glTF's normalization of component type `component_type` to the integer value c
/// (identity for kFloat and for normalized = false).
double dequantize(double c, int component_type, bool normalized);

}  // namespace remesh::io::detail::gltf

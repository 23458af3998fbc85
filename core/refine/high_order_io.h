#pragma once
/// @file high_order_io.h
/// Writers (and minimal readers, for round-trip tests) of curved triangle meshes:
/// Gmsh MSH 4.1 ASCII (element types 2/9/21) and VTK XML UnstructuredGrid .vtu, ASCII
/// (cell types 5/22/69: VTK_TRIANGLE, VTK_QUADRATIC_TRIANGLE, VTK_LAGRANGE_TRIANGLE).
/// Both formats use the node order of refine.h (docs/ALGORITHMS.md §8, R:S6).

#include <string>
#include <vector>

#include "core/refine/high_order_mesh.h"

namespace remesh::refine {

/// The curved-mesh formats written here, by name: "msh" (msh_string), "vtu" (vtu_string).
const std::vector<std::string>& refined_format_names();

/// Gmsh element type of an order-1/2/3 triangle (2, 9, 21). @throws InvalidInput otherwise.
int gmsh_element_type(int order);
/// VTK cell type of an order-1/2/3 triangle (5, 22, 69). @throws InvalidInput otherwise.
int vtk_cell_type(int order);

/// MSH 4.1 ASCII text: one surface entity, one node block (tags 1..N), one element block.
std::string msh_string(const HighOrderMesh& mesh);
/// VTU ASCII text (Float64 points, Int64 connectivity/offsets, UInt8 types).
std::string vtu_string(const HighOrderMesh& mesh);

/// @throws InvalidInput if the file cannot be written.
void write_msh(const HighOrderMesh& mesh, const std::string& path);
void write_vtu(const HighOrderMesh& mesh, const std::string& path);

/// Minimal MSH 4.1 ASCII reader for triangle meshes of one order (all triangle element
/// blocks; other element types are skipped). Node tags are renumbered to 0-based indices.
/// @throws InvalidInput on malformed input (the message names the section).
HighOrderMesh read_msh(const std::string& path);
/// Minimal reader of ASCII .vtu files as written by write_vtu (one Piece, triangle cells).
/// @throws InvalidInput on malformed input or mixed cell types.
HighOrderMesh read_vtu(const std::string& path);

}  // namespace remesh::refine

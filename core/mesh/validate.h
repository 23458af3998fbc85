#pragma once
/// @file validate.h
/// Mesh validation: raw index arrays before a half-edge mesh is built (validate_soup), and an
/// already-built TriMesh (validate). Each problem is reported with the element it concerns.

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include "core/mesh/tri_mesh.h"

namespace remesh {

enum class IssueKind {
  kNonFiniteCoordinate,      ///< element = vertex
  kIndexOutOfRange,          ///< element = face, other = the bad index
  kDegenerateFace,           ///< element = face (repeated index or zero area)
  kDuplicateFace,            ///< element = face, other = the earlier face on the same vertex set
  kNonManifoldEdge,          ///< element, other = the edge's vertices (element < other)
  kNonManifoldVertex,        ///< element = vertex (its fan is not one disk or half-disk)
  kInconsistentOrientation,  ///< element, other = the two faces traversing an edge the same way
  kIsolatedVertex,           ///< element = vertex (a warning, not an error)
};

/// Short name of a kind, e.g. "non-manifold edge".
const char* to_string(IssueKind kind);
/// Whether a kind makes the mesh unusable (everything but kIsolatedVertex).
bool is_error(IssueKind kind);

struct Issue {
  IssueKind kind;
  int element = -1;     ///< vertex or face index (see IssueKind)
  std::string message;  ///< names the element, e.g. "face 12: repeated vertex index 4"
  int other = -1;       ///< second element where there is one (see IssueKind), else -1
};

struct ValidationReport {
  std::vector<Issue> issues;              ///< the first ValidateOptions::max_issues issues found
  size_t n_issues = 0;                    ///< all issues found (stored or not)
  size_t n_errors = 0;                    ///< issues with is_error(kind)
  size_t n_warnings = 0;                  ///< the rest
  std::array<size_t, 8> count_by_kind{};  ///< indexed by IssueKind

  int n_vertices = 0;        ///< all vertices, isolated ones included
  int n_faces = 0;           ///< faces used for topology (out-of-range/repeated/duplicate excluded)
  int n_edges = 0;           ///< distinct undirected edges of those faces
  int n_boundary_edges = 0;  ///< edges with exactly one face
  int n_boundary_loops = 0;  ///< connected components of the boundary edges
  int n_components = 0;      ///< edge-connected components of the faces
  int euler_characteristic = 0;  ///< V - E + F, V = vertices used by faces (isolated excluded)
  bool closed = false;           ///< at least one face and no boundary edge

  /// No errors (warnings allowed).
  bool ok() const { return n_errors == 0; }
  size_t count(IssueKind kind) const { return count_by_kind[static_cast<size_t>(kind)]; }
  /// One line: counts and the issue tally, e.g. "V=8 F=12 E=18 chi=2 closed, 0 issues".
  std::string summary() const;
};

struct ValidateOptions {
  size_t max_issues = 100;  ///< issues stored in the report (all are counted)
  /// A face is degenerate if |N_t| <= min_relative_area * (longest edge)^2 (N_t = cross product);
  /// 0 flags only exactly zero areas.
  double min_relative_area = 1e-14;
};

/// Inspects raw arrays before they are turned into a half-edge mesh: non-finite coordinates,
/// out-of-range indices, degenerate and duplicate faces, non-manifold edges and vertices,
/// inconsistent orientation, isolated vertices; plus boundary loops, components and Euler
/// characteristic.
/// @param points vertex positions; @param faces index triples (counter-clockwise = outward).
ValidationReport validate_soup(const std::vector<Vec3>& points,
                               const std::vector<std::array<int, 3>>& faces,
                               const ValidateOptions& options = {});

/// Checks an already-built mesh (deleted elements skipped): non-finite points, degenerate faces,
/// non-manifold vertices (OpenMesh "complex" vertices with several boundary gaps), isolated
/// vertices; plus boundary loops, components and Euler characteristic.
ValidationReport validate(const TriMesh& mesh, const ValidateOptions& options = {});

/// Throws unless report.ok(): TopologyError for a first error that is a non-manifold edge or
/// vertex or an orientation problem, InvalidInput otherwise; the message is the first error's,
/// followed by the total number of issues.
void require_valid(const ValidationReport& report);
/// require_valid(validate_soup(points, faces)).
void require_valid(const std::vector<Vec3>& points, const std::vector<std::array<int, 3>>& faces);
/// require_valid(validate(mesh)).
void require_valid(const TriMesh& mesh);

}  // namespace remesh

#pragma once
/// @file report.h
/// The job report: one self-contained HTML file (no network access needed to open it) with the
/// job's options, stages, timings and warnings, per-iteration plots, angle histograms of the
/// input and the output, and an interactive 3D viewer of both (three.js, inlined), faces
/// coloured by their smallest angle or, with an analytic reference, by their error.
/// The CLI's `--report` and the server's JobSpec.report both call report_html().

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "core/mesh/tri_mesh.h"
#include "core/pipeline/pipeline.h"
#include "core/shapes/implicit_surface.h"

namespace remesh::report {

struct ReportOptions {
  std::string input_name = "input";    ///< shown as the title
  std::string output_name = "output";
  /// Meshes with more faces are shown decimated (vertex clustering on a grid) to about this
  /// many faces; the colours then show the worst value near each displayed face. The data
  /// written to the output file are never touched.
  size_t max_display_faces = 300000;
};

/// The job's options as (name, value) rows, with the CLI's option names.
std::vector<std::pair<std::string, std::string>> option_rows(const pipeline::JobOptions& options);

/// The HTML report of a finished job. `input` is the mesh as the pipeline received it (after
/// the decoder's repair), `result` what run_pipeline returned.
std::string report_html(const TriMesh& input, const pipeline::JobResult& result,
                        const pipeline::JobOptions& options, const ReportOptions& report = {});

/// A mesh prepared for display: float32 positions, uint32 triangles, per displayed face the
/// smallest angle (degrees) and, with a reference, the error; feature edges as index pairs.
struct DisplayMesh {
  std::vector<float> positions;
  std::vector<uint32_t> indices;
  std::vector<float> face_min_angle;
  std::vector<float> face_error;  ///< empty without a reference
  std::vector<uint32_t> feature_edges;
  size_t source_faces = 0;
  bool decimated = false;
};

/// `reference` may be null. `mesh` must have no deleted elements.
DisplayMesh display_mesh(const TriMesh& mesh, const shapes::ImplicitSurface* reference,
                         size_t max_faces);

}  // namespace remesh::report

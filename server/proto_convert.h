#pragma once
/// @file proto_convert.h
/// Conversion between the wire types (remesh.v1, proto/remesh/v1/remesh.proto) and the core's
/// types. The only place that knows both; used by the server and the client library.

#include <optional>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/pipeline/metrics.h"
#include "core/pipeline/pipeline.h"
#include "remesh/v1/remesh.pb.h"

namespace remesh::convert {

/// Proto job options -> core options (0/UNSPECIFIED fields take the core's defaults).
/// `max_iterations` is not on the wire: the caller sets the server's limit.
/// @throws InvalidInput naming the field on an unknown enum value.
pipeline::JobOptions to_core(const v1::JobOptions& p);
v1::JobOptions to_proto(const pipeline::JobOptions& o);

v1::IterationMetrics to_proto(const pipeline::IterationMetrics& m);
pipeline::IterationMetrics to_core(const v1::IterationMetrics& p);

v1::StageTiming to_proto(const pipeline::StageTiming& t);
pipeline::StageTiming to_core(const v1::StageTiming& p);

/// A proto mesh format that core::io can decode/encode (linear meshes), or nullopt for
/// UNSPECIFIED and the refined-only formats (GMSH, VTU).
std::optional<io::MeshFormat> to_core(v1::MeshFormat f);
v1::MeshFormat to_proto(io::MeshFormat f);

/// The proto format of a file name, by extension (.obj .drc .ply .off .stl .msh .vtu),
/// case-insensitive. @throws InvalidInput naming the path for other extensions.
v1::MeshFormat format_from_path(std::string_view path);
/// "obj", "draco", "ply", "off", "stl", "msh", "vtu" ("unspecified" for 0).
std::string_view format_name(v1::MeshFormat f);

}  // namespace remesh::convert

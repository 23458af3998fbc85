#pragma once
/// @file cli_support.h
/// Pieces of the remesh-client CLI that need no gRPC: output targets by extension, result
/// encoding (shared by `run`; the server encodes the same way, so submit == run), the
/// JSON Lines metrics file, the live progress line, one-line errors.

#include <exception>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/pipeline/pipeline.h"

namespace remesh::cli {

/// Where a result goes: a linear mesh format, or a refined (.msh / .vtu) writer.
struct OutputTarget {
  std::string name;                 ///< "obj", "draco", "ply", "off", "stl", "glb", "msh", "vtu"
  std::optional<io::MeshFormat> linear;  ///< set for linear formats
};

/// The target of an output path by extension. @throws InvalidInput naming the path on an
/// unknown extension, or .msh/.vtu without refine (or without refined writers in the build).
OutputTarget output_target(const std::string& path, const pipeline::JobOptions& options);
/// Encodes a job's result for `target` (bytes identical to the server's encoding).
std::string encode_result(const pipeline::JobResult& result, const OutputTarget& target,
                          const io::EncodeOptions& encode);

std::string read_file(const std::string& path);  ///< @throws InvalidInput naming the path
void write_file(const std::string& path, const std::string& bytes);  ///< same
std::string trim(std::string s);
/// The file name of a path, without its directories ("a/b/spot.obj" -> "spot.obj").
std::string base_name(const std::string& path);

/// --metrics FILE: one JSON object per iteration (pipeline::to_json), then the summary line.
class MetricsWriter {
 public:
  explicit MetricsWriter(const std::string& path);  ///< "" = no file
  void iteration(const pipeline::IterationMetrics& m);
  void summary(const pipeline::IterationMetrics& m, const std::string& status,
               const std::vector<pipeline::StageTiming>& timings);
  /// A summary line for a failed job: the last metrics seen, status "error: <reason>".
  void failure(const std::string& reason);

 private:
  std::unique_ptr<std::ofstream> out_;
  pipeline::IterationMetrics last_;
};

/// The live progress line on stderr (stage, iteration, angles, folds, ref accuracy).
class Progress {
 public:
  explicit Progress(bool quiet);
  void operator()(const pipeline::IterationMetrics& m);
  void done();  ///< ends a live (\r) line

 private:
  bool quiet_, tty_, open_line_ = false;
};

/// Explicit feature edges from a text file: one pair of 0-based vertex indices per line
/// ("12 13"; '#' starts a comment). @throws InvalidInput naming the file and line.
std::vector<std::pair<int, int>> read_feature_pairs(const std::string& path);

/// The job's warnings on stderr, one "remesh-client: warning: <what>" line each (not quiet).
void print_warnings(const std::vector<std::string>& warnings, bool quiet);

/// One line, no newlines inside: "remesh-client: error: <what>".
void print_error(const std::exception& e);

}  // namespace remesh::cli

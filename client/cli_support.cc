#include "client/cli_support.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "core/util/errors.h"
#if __has_include("core/refine/high_order_io.h")
#include "core/refine/high_order_io.h"
#define REMESH_HAVE_REFINED_WRITERS 1
#else
#define REMESH_HAVE_REFINED_WRITERS 0
#endif

namespace remesh::cli {
namespace {

std::string extension(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const auto dot = path.rfind('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

}  // namespace

OutputTarget output_target(const std::string& path, const pipeline::JobOptions& options) {
  const std::string ext = extension(path);
  if (ext == ".msh" || ext == ".vtu") {
    if (!REMESH_HAVE_REFINED_WRITERS)
      throw InvalidInput(path + ": refined-mesh output (.msh/.vtu) is not available in this build");
    if (options.refine == pipeline::RefineOrder::none)
      throw InvalidInput(path + ": .msh/.vtu output needs --refine quadratic|cubic");
    return {ext.substr(1), std::nullopt};
  }
  if (ext == ".gltf") throw InvalidInput(path + ": glTF output is binary only: write a .glb file");
  const auto f = io::format_from_path(path);
  return {std::string(io::format_name(f)), f};
}

std::string encode_result(const pipeline::JobResult& result, const OutputTarget& target,
                          const io::EncodeOptions& encode) {
  if (target.linear) return io::encode_mesh(result.mesh, *target.linear, encode);
#if REMESH_HAVE_REFINED_WRITERS
  if (!result.refined) throw SolverError("refine: the pipeline returned no refined mesh");
  return target.name == "msh" ? refine::msh_string(*result.refined)
                              : refine::vtu_string(*result.refined);
#else
  throw InvalidInput("refined-mesh output is not available in this build");
#endif
}

std::string base_name(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InvalidInput(path + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InvalidInput(path + ": read error");
  return s.str();
}

void write_file(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw InvalidInput(path + ": cannot open for writing");
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  out.close();
  if (!out) throw InvalidInput(path + ": write error");
}

std::string trim(std::string s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  const auto e = s.find_last_not_of(" \t\r\n");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

MetricsWriter::MetricsWriter(const std::string& path) {
  if (path.empty()) return;
  out_ = std::make_unique<std::ofstream>(path, std::ios::trunc);
  if (!*out_) throw InvalidInput(path + ": cannot open the metrics file for writing");
}

void MetricsWriter::iteration(const pipeline::IterationMetrics& m) {
  last_ = m;
  if (out_) *out_ << pipeline::to_json(m) << "\n" << std::flush;
}

void MetricsWriter::summary(const pipeline::IterationMetrics& m, const std::string& status,
                            const std::vector<pipeline::StageTiming>& timings) {
  if (out_) *out_ << pipeline::to_json(m, status, timings) << "\n" << std::flush;
}

void MetricsWriter::failure(const std::string& reason) {
  auto m = last_;
  m.stage = "summary";
  summary(m, "error: " + reason, {});
}

Progress::Progress(bool quiet) : quiet_(quiet), tty_(isatty(STDERR_FILENO) != 0) {}

void Progress::operator()(const pipeline::IterationMetrics& m) {
  if (quiet_) return;
  char buf[512];
  int n = std::snprintf(buf, sizeof buf,
                        "[%-8s %4d] V %lld  min %.2f deg  max %.2f deg  folds %lld",
                        m.stage.c_str(), m.iteration, static_cast<long long>(m.vertices),
                        m.min_angle_deg, m.max_angle_deg, static_cast<long long>(m.folded));
  if (m.faceted_dist_max && n > 0 && n < static_cast<int>(sizeof buf))
    n += std::snprintf(buf + n, sizeof buf - n, "  faceted %.3e", *m.faceted_dist_max);
  if (m.ref && n > 0 && n < static_cast<int>(sizeof buf))
    n += std::snprintf(buf + n, sizeof buf - n, "  ref dist %.3e  faceted %.3e  normal %.3e  H %.3e",
                       m.ref->ref_dist_max, m.ref->ref_faceted_dist_max,
                       m.ref->ref_normal_err_max, m.ref->ref_mean_curv_err_max);
  if (m.evolve && n > 0 && n < static_cast<int>(sizeof buf))
    std::snprintf(buf + n, sizeof buf - n, "  t %.4g", m.evolve->time);
  if (tty_) {
    std::cerr << "\r\033[K" << buf << std::flush;
    open_line_ = true;
  } else {
    std::cerr << buf << "\n";
  }
}

void Progress::done() {
  if (open_line_) std::cerr << "\n";
  open_line_ = false;
}

void print_error(const std::exception& e) {
  std::string msg = e.what();
  std::replace(msg.begin(), msg.end(), '\n', ' ');
  std::replace(msg.begin(), msg.end(), '\r', ' ');
  std::cerr << "remesh-client: error: " << msg << std::endl;
}

std::vector<std::pair<int, int>> read_feature_pairs(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InvalidInput("--features: cannot read '" + path + "'");
  std::vector<std::pair<int, int>> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    line = line.substr(0, line.find('#'));
    std::istringstream ls(line);
    long long a = 0, b = 0;
    std::string rest;
    if (!(ls >> a)) continue;  // blank or comment line
    if (!(ls >> b) || (ls >> rest) || a < 0 || b < 0 || a > 0x7fffffff || b > 0x7fffffff)
      throw InvalidInput("--features: " + path + " line " + std::to_string(n) +
                         ": expected two vertex indices >= 0, got '" + line + "'");
    out.emplace_back(static_cast<int>(a), static_cast<int>(b));
  }
  return out;
}

void print_warnings(const std::vector<std::string>& warnings, bool quiet) {
  if (quiet) return;
  for (const auto& w : warnings) std::cerr << "remesh-client: warning: " << w << std::endl;
}

}  // namespace remesh::cli

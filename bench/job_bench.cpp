// Whole-job benchmark: what a user waits for. Runs `remesh-client run IN OUT ...` (the CLI, so
// read, every stage and write are included) as a child process and reports
//   scaling   lat-long unit spheres of about 10k, 100k and 1M vertices (71 x 142, 225 x 448,
//             708 x 1416 rings x segments, poles included), --optimize 3: wall time, each stage's
//             time (the summary's timings; "io" = wall - stages: process start, read, write),
//             peak RSS (wait4) per vertex, and the log-log exponents of every stage; with
//             --adapt the job is --optimize 5 --adapt --target-edge-rel 1 (the adapt stage's time);
//   quality   time to quality: the minimum angle after each iteration against the seconds
//             since the start (the metrics' elapsed_s plus the read time), for --optimize N and
//             --optimize N --adapt --target-edge-rel 1, on the 100k sphere and the real meshes
//             of tests/data; with --cgal RUNNER also CGAL's isotropic_remeshing (the
//             peer runner, a separate program built outside the tree) for 1..5 iterations at
//             the input's mean edge, each a separate timed run.
//   job_bench CLIENT [scaling] [quality] [--adapt] [--cgal RUNNER] [--work DIR] [--max-size N]
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "core/io/mesh_io.h"
#include "core/quality/quality.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"

namespace {

using namespace remesh;
namespace fs = std::filesystem;

struct Run {
  double wall = 0;
  long rss_kb = 0;
  int rc = -1;
};

/// Runs argv as a child; wall time and its peak RSS.
Run spawn(const std::vector<std::string>& argv) {
  std::vector<char*> a;
  for (const auto& s : argv) a.push_back(const_cast<char*>(s.c_str()));
  a.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    execv(a[0], a.data());
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  Run r;
  r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.rss_kb = ru.ru_maxrss;
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// The number after "key": in a JSON line (the metrics file's flat objects).
double field(const std::string& line, const std::string& key, size_t from = 0) {
  const size_t at = line.find("\"" + key + "\":", from);
  if (at == std::string::npos) return NAN;
  return std::strtod(line.c_str() + at + key.size() + 3, nullptr);
}

struct Metrics {
  std::vector<std::pair<double, double>> curve;  ///< (elapsed_s, min angle) per record
  std::map<std::string, double> stages;          ///< summary timings
  double min_angle = 0, max_angle = 0;
  long vertices = 0;
};

Metrics read_metrics(const std::string& path) {
  Metrics m;
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line)) {
    if (line.find("\"stage\":\"summary\"") != std::string::npos) {
      last = line;
      continue;
    }
    m.curve.emplace_back(field(line, "elapsed_s"), field(line, "min_angle_deg"));
  }
  m.min_angle = field(last, "min_angle_deg");
  m.max_angle = field(last, "max_angle_deg");
  m.vertices = static_cast<long>(field(last, "vertices"));
  for (size_t at = last.find("\"timings\""); at != std::string::npos;) {
    const size_t s = last.find("\"stage\":\"", at);
    if (s == std::string::npos) break;
    const size_t e = last.find('"', s + 9);
    m.stages[last.substr(s + 9, e - s - 9)] += field(last, "seconds", e);
    at = e;
  }
  return m;
}

struct Args {
  std::string client, cgal, work = "/tmp/job_bench";
  bool scaling = false, quality = false;
  bool adapt = false;  ///< scaling with --optimize 5 --adapt --target-edge-rel 1
  long max_size = 2'000'000;
};

void scaling(const Args& a) {
  struct Size {
    int rings, segments;
  };
  const std::vector<Size> sizes{{71, 142}, {225, 448}, {708, 1416}};
  const std::vector<std::string> job =
      a.adapt ? std::vector<std::string>{"--optimize", "5", "--adapt", "--target-edge-rel", "1"}
              : std::vector<std::string>{"--optimize", "3"};
  const char* last = a.adapt ? "adapt" : "optimize";
  std::string job_text;
  for (const auto& w : job) job_text += " " + w;
  std::printf("\n== scaling: remesh-client run SPHERE OUT.obj%s (wall and per stage, s)\n", job_text.c_str());
  std::printf("%9s %8s %8s %8s %8s %8s %10s %9s\n", "vertices", "wall", "io", "input", "untangle",
              last, "peak MB", "B/vertex");
  std::vector<double> n;
  std::map<std::string, std::vector<double>> t;
  for (const auto& s : sizes) {
    const TriMesh mesh = shapes::latlong_mesh(shapes::Sphere(1.0), s.rings, s.segments);
    if (static_cast<long>(mesh.n_vertices()) > a.max_size) break;
    const std::string in = a.work + "/sphere_" + std::to_string(mesh.n_vertices()) + ".obj";
    io::write_mesh_file(mesh, in);
    const std::string metrics = a.work + "/scaling.jsonl";
    std::vector<std::string> argv{a.client, "run", in, a.work + "/out.obj"};
    argv.insert(argv.end(), job.begin(), job.end());
    argv.insert(argv.end(), {"--quiet", "--metrics", metrics});
    const Run r = spawn(argv);
    if (r.rc != 0) {
      std::printf("run failed (rc %d)\n", r.rc);
      return;
    }
    Metrics m = read_metrics(metrics);
    double stages = 0;
    for (const auto& [k, v] : m.stages) stages += v;
    m.stages["io"] = r.wall - stages;
    m.stages["wall"] = r.wall;
    const double nv = static_cast<double>(mesh.n_vertices());
    std::printf("%9.0f %8.2f %8.2f %8.2f %8.2f %8.2f %10.1f %9.0f\n", nv, r.wall, m.stages["io"],
                m.stages["input"], m.stages["untangle"], m.stages[last], r.rss_kb / 1024.0,
                r.rss_kb * 1024.0 / nv);
    n.push_back(nv);
    for (const char* k : {"wall", "io", "input", "untangle", last}) t[k].push_back(m.stages[k]);
  }
  if (n.size() < 2) return;
  std::printf("log-log exponents (least squares over the sizes):");
  for (const auto& [k, v] : t) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int c = 0;
    for (size_t i = 0; i < n.size(); ++i) {
      if (!(v[i] > 0)) continue;
      const double x = std::log(n[i]), y = std::log(v[i]);
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++c;
    }
    if (c >= 2) std::printf("  %s %.2f", k.c_str(), (c * sxy - sx * sy) / (c * sxx - sx * sx));
  }
  std::printf("\n");
}

void print_curve(const char* who, const Metrics& m, double offset) {
  std::printf("  %-34s", who);
  for (const auto& [s, angle] : m.curve) std::printf(" %.2fs:%.1f", s + offset, angle);
  std::printf("\n");
}

void time_to_quality(const Args& a) {
  std::vector<std::pair<std::string, std::string>> inputs;
  {
    const TriMesh s = shapes::latlong_mesh(shapes::Sphere(1.0), 225, 448);
    const std::string p = a.work + "/sphere100k.obj";
    io::write_mesh_file(s, p);
    inputs.emplace_back("sphere 100k", p);
  }
  for (const char* name : {"spot", "fandisk", "stanford-bunny", "teapot", "suzanne", "beetle-alt"})
    inputs.emplace_back(name, std::string(REMESH_REAL_DATA) + "/" + name + ".obj");
  std::printf("\n== time to quality: (seconds since start : min angle) after each record\n");
  for (const auto& [name, path] : inputs) {
    const TriMesh in = io::read_mesh_file(path, {.repair = true});
    const double h = quality::mean_edge_length(in);
    std::printf("%s (%zu vertices, input min angle %.1f)\n", name.c_str(), in.n_vertices(),
                quality::quality_report(in).min_angle_deg);
    for (int adapt = 0; adapt < 2; ++adapt) {
      std::vector<std::string> argv{a.client, "run", path, a.work + "/out.obj", "--optimize",
                                    "5", "--quiet", "--metrics", a.work + "/q.jsonl"};
      if (adapt) argv.insert(argv.end(), {"--adapt", "--target-edge-rel", "1"});
      const Run r = spawn(argv);
      if (r.rc != 0) {
        std::printf("  run failed (rc %d)\n", r.rc);
        continue;
      }
      const Metrics m = read_metrics(a.work + "/q.jsonl");
      const double last = m.curve.empty() ? 0 : m.curve.back().first;
      char label[96];
      std::snprintf(label, sizeof label, "ours %s (%.2f s, %.1f/%.1f)",
                    adapt ? "--optimize 5 --adapt" : "--optimize 5", r.wall, m.min_angle,
                    m.max_angle);
      print_curve(label, m, std::max(0.0, r.wall - last) * 0.5);  // about half the I/O is reading
    }
    if (a.cgal.empty()) continue;
    std::printf("  %-34s", "CGAL isotropic_remeshing (h = mean)");
    for (int iters = 1; iters <= 5; ++iters) {
      const std::string out = a.work + "/cgal.obj";
      const Run r = spawn({a.cgal, path, out, "--target-edge", std::to_string(h), "--iters",
                           std::to_string(iters)});
      if (r.rc != 0) {
        std::printf(" (rc %d)", r.rc);
        break;
      }
      const TriMesh o = io::read_mesh_file(out, {.repair = true});
      std::printf(" %.2fs:%.1f", r.wall, quality::quality_report(o).min_angle_deg);
    }
    std::printf("\n");
  }
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    if (s == "scaling") a.scaling = true;
    else if (s == "quality") a.quality = true;
    else if (s == "--adapt") a.adapt = true;
    else if (s == "--cgal" && i + 1 < argc) a.cgal = argv[++i];
    else if (s == "--work" && i + 1 < argc) a.work = argv[++i];
    else if (s == "--max-size" && i + 1 < argc) a.max_size = std::atol(argv[++i]);
    else if (a.client.empty()) a.client = s;
    else {
      std::fprintf(stderr, "job_bench: unknown argument %s\n", s.c_str());
      return 2;
    }
  }
  if (a.client.empty()) {
    std::fprintf(stderr, "usage: job_bench CLIENT [scaling] [quality] [--adapt] [--cgal RUNNER] [--work DIR] [--max-size N]\n");
    return 2;
  }
  if (!a.scaling && !a.quality) a.scaling = a.quality = true;
  fs::create_directories(a.work);
  if (a.scaling) scaling(a);
  if (a.quality) time_to_quality(a);
  return 0;
}

// remesh-client: the CLI (docs/ARCHITECTURE.md §5).
//   run IN OUT [job options]                in-process (core only)
//   submit IN OUT [--server H:P] [...]      through the gRPC service (REMESH_WITH_SERVICE)
//   batch IN_DIR|LIST OUT_DIR [--server TARGET] [--jobs N] [...]   a collection (client/batch.h)
//   health / info [--server H:P]
//   generate SHAPE OUT                      test meshes (latlong-harmonic, latlong-sphere, ...)
// Exit codes: 0 ok, 1 the job or call failed (reason on one line on stderr), 2 bad usage.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "client/cli_support.h"
#include "core/io/mesh_io.h"
#include "core/pipeline/pipeline.h"
#include "core/report/report.h"
#include "core/shapes/feature_shapes.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "core/util/errors.h"
#if REMESH_WITH_SERVICE
#include "client/batch.h"
#include "client/remesh_client.h"
#endif

namespace cli = remesh::cli;
namespace pipeline = remesh::pipeline;

namespace {

struct JobArgs {
  int optimize = 0;
  bool untangle = false, adapt = false, quiet = false;
  double target_edge = 0, target_edge_rel = 0;
  std::string refine, projection = "walf", surface = "input", reference, repair = "on";
  int degree = 2;
  double evolve = 0, dt = 0;
  int adapt_every = 5;
  std::string metrics_file;
  int draco_bits = 0;
  bool glb_plain = false;
  std::string report_file;
  double feature_angle = 60;
  std::string features_file;
  double tolerance = 0, tolerance_rel = 0, min_edge = 0, max_edge = 0, gradation = 1.5;
};

void add_job_options(CLI::App* c, JobArgs& a) {
  c->add_option("--optimize", a.optimize, "variational optimization iterations (with flips)");
  c->add_flag("--untangle", a.untangle, "force untangling (it also runs when folds are found)");
  c->add_flag("--adapt", a.adapt, "split/collapse towards --target-edge or --target-edge-rel");
  c->add_option("--target-edge", a.target_edge, "absolute target edge length H");
  c->add_option("--target-edge-rel", a.target_edge_rel, "target edge = F x input mean edge");
  c->add_option("--refine", a.refine, "output 6- or 10-node triangles (.msh or .vtu)")
      ->check(CLI::IsMember({"quadratic", "cubic"}));
  c->add_option("--degree", a.degree, "fitting degree 1..6");
  c->add_option("--projection", a.projection, "walf|linear|walton|none")
      ->check(CLI::IsMember({"walf", "linear", "walton", "none"}));
  c->add_option("--surface", a.surface,
                "put points on the reconstruction of the input (input, default) or of every "
                "iteration (iteration)")
      ->check(CLI::IsMember({"input", "iteration"}));
  c->add_option("--repair", a.repair,
                "repair the input first (on, default: welding, duplicate and zero-area faces, "
                "orientation, non-manifold edges and vertices) or refuse what needs it (off)")
      ->check(CLI::IsMember({"on", "off"}));
  c->add_option("--feature-angle", a.feature_angle,
                "creases: edges whose faces turn by more than DEG (default 60; 0 = only explicit "
                "and boundary features)");
  c->add_option("--features", a.features_file,
                "explicit feature edges: a text file of 0-based vertex index pairs, one pair per "
                "line (OBJ inputs may also carry `l` polylines)");
  c->add_option("--tolerance", a.tolerance,
                "error-driven sizing: adapt so that the triangles are within EPS of the surface "
                "(local edge from the curvature; implies --adapt)");
  c->add_option("--tolerance-rel", a.tolerance_rel, "the same, EPS = F x the bounding-box diagonal");
  c->add_option("--min-edge", a.min_edge, "sizing: smallest edge (default 1e-3 x the diagonal)");
  c->add_option("--max-edge", a.max_edge, "sizing: largest edge (default 0.2 x the diagonal)");
  c->add_option("--gradation", a.gradation,
                "sizing: neighbouring sizes grow by at most (G - 1) x their distance (default 1.5)");
  c->add_option("--reference", a.reference,
                "sphere:r=1 | torus:R=1,r=0.3 | ellipsoid:a=1,b=2,c=3 | harmonic:eps=0.5");
  c->add_option("--evolve", a.evolve, "mean-curvature flow end time T");
  c->add_option("--dt", a.dt, "mean-curvature flow time step (0 = automatic)");
  c->add_option("--adapt-every", a.adapt_every, "evolve: adapt/optimize every K steps");
  c->add_option("--metrics", a.metrics_file, "JSON Lines: one object per iteration, then summary");
  c->add_option("--draco-bits", a.draco_bits,
                 "Draco (.drc, .glb) output quantization bits (0 = lossless)");
  c->add_flag("--glb-plain", a.glb_plain, ".glb output without Draco compression");
  c->add_option("--report", a.report_file,
                "also write a self-contained HTML report (plots, histograms, 3D viewer)");
  c->add_flag("--quiet", a.quiet, "no progress on stderr");
}

pipeline::JobOptions job_options(const JobArgs& a) {
  // The same check for run and submit: on the wire degree 0 would mean "the default", so
  // without it `submit --degree 0` would silently run degree 2 where `run` refuses.
  if (a.degree < 1 || a.degree > 6)
    throw remesh::InvalidInput("--degree: " + std::to_string(a.degree) +
                               " is out of range (1..6)");
  pipeline::JobOptions o;
  o.optimize_iterations = a.optimize;
  o.untangle = a.untangle;
  o.adapt = a.adapt;
  o.target_edge = a.target_edge;
  o.target_edge_rel = a.target_edge_rel;
  o.refine = pipeline::parse_refine(a.refine);
  o.degree = a.degree;
  o.projection = pipeline::parse_projection(a.projection);
  o.surface = pipeline::parse_surface(a.surface);
  o.repair = a.repair == "on";
  o.reference = a.reference;
  o.evolve_time = a.evolve;
  o.evolve_dt = a.dt;
  o.adapt_every = a.adapt_every;
  o.feature_angle_deg = a.feature_angle;
  o.tolerance = a.tolerance;
  o.tolerance_rel = a.tolerance_rel;
  o.min_edge = a.min_edge;
  o.max_edge = a.max_edge;
  o.gradation = a.gradation;
  if (!a.features_file.empty()) o.feature_edges = cli::read_feature_pairs(a.features_file);
  return o;
}

remesh::io::EncodeOptions encode_options(const JobArgs& a) {
  remesh::io::EncodeOptions e;
  e.draco_quantization_bits = a.draco_bits;
  e.glb_draco = !a.glb_plain;
  return e;
}

int cmd_run(const std::string& in, const std::string& out, const JobArgs& a) {
  auto options = job_options(a);
  const auto target = cli::output_target(out, options);  // checks OUT before the work
  pipeline::validate_options(options);
  cli::MetricsWriter metrics(a.metrics_file);
  cli::Progress progress(a.quiet);
  remesh::io::DecodeReport decoded;
  remesh::TriMesh mesh = remesh::io::read_mesh_file(in, {.repair = options.repair}, &decoded);
  options.feature_edges.insert(options.feature_edges.end(), decoded.feature_edges.begin(),
                               decoded.feature_edges.end());
  std::optional<remesh::TriMesh> report_input;  // the report shows it beside the result
  if (!a.report_file.empty()) report_input = mesh;
  try {
    auto result = pipeline::run_pipeline(std::move(mesh), options, decoded.repair,
                                         [&](const auto& m) {
                                           progress(m);
                                           metrics.iteration(m);
                                         });
    result.warnings.insert(result.warnings.begin(), decoded.warnings.begin(),
                           decoded.warnings.end());
    progress.done();
    cli::print_warnings(result.warnings, a.quiet);
    result.mesh.garbage_collection();
    cli::write_file(out, cli::encode_result(result, target, encode_options(a)));
    metrics.summary(result.summary, "ok", result.timings);
    if (report_input)
      cli::write_file(a.report_file,
                      remesh::report::report_html(*report_input, result, options,
                                                  {.input_name = cli::base_name(in),
                                                   .output_name = cli::base_name(out)}));
    return 0;
  } catch (const std::exception& e) {
    progress.done();
    metrics.failure(e.what());
    throw;
  }
}

#if REMESH_WITH_SERVICE
remesh::client::ClientOptions client_options(const std::string& server, int retries, double timeout,
                                             const std::string& token_file,
                                             const std::string& tls_ca) {
  remesh::client::ClientOptions o;
  o.server = server;
  o.retries = retries;
  o.timeout_s = timeout;
  if (!token_file.empty()) o.auth_token = cli::trim(cli::read_file(token_file));
  if (!tls_ca.empty()) o.tls_root_pem = cli::read_file(tls_ca);
  return o;
}

std::string json_list(const std::vector<std::string>& v) {
  std::string r = "[";
  for (size_t i = 0; i < v.size(); ++i) r += (i ? ",\"" : "\"") + v[i] + "\"";
  return r + "]";
}

std::string info_json(const remesh::client::ServerInfo& i) {
  std::ostringstream o;
  o << "{\"version\":\"" << i.version << "\",\"input_formats\":" << json_list(i.input_formats)
    << ",\"output_formats\":" << json_list(i.output_formats)
    << ",\"stages\":" << json_list(i.stages) << ",\"workers\":" << i.workers
    << ",\"queue_capacity\":" << i.queue_capacity << ",\"queue_depth\":" << i.queue_depth
    << ",\"running_jobs\":" << i.running_jobs << ",\"max_mesh_bytes\":" << i.max_mesh_bytes
    << ",\"max_vertices\":" << i.max_vertices << ",\"max_iterations\":" << i.max_iterations
    << ",\"job_time_limit_s\":" << i.job_time_limit_s
    << ",\"auth_required\":" << (i.auth_required ? "true" : "false")
    << ",\"tls\":" << (i.tls ? "true" : "false") << "}";
  return o.str();
}

int cmd_submit(const std::string& in, const std::string& out, const JobArgs& a,
               const remesh::client::ClientOptions& copt) {
  const auto options = job_options(a);
  const auto target = cli::output_target(out, options);
  remesh::client::Job job;
  job.mesh = cli::read_file(in);
  job.input_format = std::string(remesh::io::format_name(remesh::io::format_from_path(in)));
  job.output_format = target.name;
  job.options = options;
  job.draco_bits = a.draco_bits;
  job.glb_uncompressed = a.glb_plain;
  job.report = !a.report_file.empty();
  job.tag = in;
  cli::MetricsWriter metrics(a.metrics_file);
  cli::Progress progress(a.quiet);
  remesh::client::RemeshClient client(copt);
  try {
    auto r = client.submit(job, [&](const auto& m) {
      progress(m);
      metrics.iteration(m);
    });
    progress.done();
    cli::print_warnings(r.warnings, a.quiet);
    cli::write_file(out, r.result);
    if (job.report) cli::write_file(a.report_file, r.report);
    metrics.summary(r.summary, "ok", r.timings);
    return 0;
  } catch (const remesh::client::RemeshError& e) {
    progress.done();
    metrics.failure(e.what());
    throw;
  }
}
int cmd_batch(const std::string& in, const std::string& out_dir, const JobArgs& a,
              const std::string& target, const std::string& format, int jobs, int attempts,
              const remesh::client::ClientOptions& copt) {
  if (!a.metrics_file.empty())
    throw remesh::InvalidInput("--metrics: not available with batch (the manifest " + out_dir +
                               "/manifest.jsonl has every job's summary)");
  if (!a.report_file.empty()) throw remesh::InvalidInput("--report: not available with batch");
  remesh::client::BatchOptions b;
  b.target = target;
  b.jobs = jobs;
  b.attempts = attempts;
  b.job.options = job_options(a);
  b.job.draco_bits = a.draco_bits;
  b.job.glb_uncompressed = a.glb_plain;
  b.client = copt;
  b.progress = !a.quiet;
  const auto items = remesh::client::batch_items(in, out_dir, format);
  const auto r = remesh::client::run_batch(items, out_dir, b);
  if (!a.quiet) {
    std::fprintf(stderr,
                 "remesh-client: batch: %zu files: %d ok, %d refused, %d failed, %d done before; "
                 "%.1f s; manifest %s/manifest.jsonl\n",
                 items.size(), r.ok, r.refused, r.failed, r.skipped, r.seconds, out_dir.c_str());
    for (const auto& rec : r.records)
      if (rec.status != "ok" && rec.status != "skipped-ok")
        std::fprintf(stderr, "remesh-client: batch: %s: %s %s: %s\n", rec.input.c_str(),
                     rec.status.c_str(), rec.code.c_str(), rec.message.c_str());
  }
  return r.all_ok() ? 0 : 1;
}
#endif

int cmd_generate(const std::string& shape, const std::string& out, int n, double eps) {
  remesh::TriMesh mesh;
  if (shape == "latlong-harmonic") {
    mesh = remesh::shapes::latlong_mesh(remesh::shapes::HarmonicSurface(eps), n, n);
  } else if (shape == "latlong-sphere") {
    mesh = remesh::shapes::latlong_mesh(remesh::shapes::Sphere(1.0), n, n);
  } else if (shape == "icosphere") {
    mesh = remesh::shapes::icosphere(n);
  } else if (shape == "latlong-ellipsoid") {  // semi-axes 1, 2.1, 3.3: curvature 0.09 .. 3.3
    mesh = remesh::shapes::latlong_mesh(remesh::shapes::Ellipsoid(1.0, 2.1, 3.3), n, 2 * n);
  } else if (shape == "cylinder") {  // flat-capped, r = L = 1, edges about 2 pi / n
    if (n < 8) throw remesh::InvalidInput("generate cylinder: --n must be >= 8");
    mesh = remesh::shapes::capped_cylinder_mesh(remesh::shapes::CappedCylinder(1.0, 1.0),
                                                2 * M_PI / n, 0.5, 1);
  } else {
    throw remesh::InvalidInput("generate: unknown shape '" + shape +
                               "' (latlong-harmonic, latlong-sphere, latlong-ellipsoid, icosphere, cylinder)");
  }
  remesh::io::write_mesh_file(mesh, out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"remesh-client: high-order surface remeshing (in-process or through the service)"};
  app.require_subcommand(1);
  JobArgs run_args, submit_args;
  std::string run_in, run_out, sub_in, sub_out;

  auto* run = app.add_subcommand("run", "remesh IN into OUT in-process (no server needed)");
  run->add_option("IN", run_in, "input mesh (.obj .drc .ply .off .stl .glb .gltf)")->required();
  run->add_option("OUT", run_out, "output mesh (.obj .drc .ply .off .stl .glb; .msh .vtu refined)")
      ->required();
  add_job_options(run, run_args);

  std::string server = "127.0.0.1:50051", token_file, tls_ca;
  int retries = 3;
  double timeout = 0;
  auto add_conn = [&](CLI::App* c) {
    c->add_option("--server", server, "HOST:PORT of remesh-server")->capture_default_str();
    c->add_option("--auth-token-file", token_file, "send 'authorization: Bearer <token>'");
    c->add_option("--tls-ca", tls_ca, "use TLS with this root certificate (PEM)");
    c->add_option("--timeout", timeout, "deadline per attempt, s (0 = none)");
  };
  auto* submit = app.add_subcommand("submit", "remesh IN into OUT on a server");
  submit->add_option("IN", sub_in, "input mesh")->required();
  submit->add_option("OUT", sub_out, "output mesh")->required();
  submit->add_option("--retries", retries, "retries on UNAVAILABLE / queue full")
      ->capture_default_str();
  add_conn(submit);
  add_job_options(submit, submit_args);
  JobArgs batch_args;
  std::string batch_in, batch_out, batch_format;
  int batch_jobs = 4, batch_attempts = 4;
  auto* batch = app.add_subcommand(
      "batch", "remesh every mesh of a directory or list file into OUT_DIR on one or more servers");
  batch->add_option("IN", batch_in, "a directory (every mesh file below it) or a list file")
      ->required();
  batch->add_option("OUT_DIR", batch_out, "outputs and manifest.jsonl (a rerun resumes)")
      ->required();
  batch->add_option("--jobs", batch_jobs, "jobs in flight")->capture_default_str();
  batch->add_option("--attempts", batch_attempts,
                    "attempts per job (retried on another replica when one goes away)")
      ->capture_default_str();
  batch->add_option("--format", batch_format, "output extension (default: the input's own)")
      ->check(CLI::IsMember({"obj", "drc", "ply", "off", "stl", "glb", "msh", "vtu"}));
  add_conn(batch);
  batch->get_option("--server")
      ->description("HOST:PORT, a DNS name of several replicas (dns:///NAME:PORT, balanced "
                    "round_robin) or a comma list of replicas");
  add_job_options(batch, batch_args);
  auto* health = app.add_subcommand("health", "grpc.health.v1 check of remesh.v1.Remesher");
  add_conn(health);
  auto* info = app.add_subcommand("info", "server version, limits, formats, workers");
  add_conn(info);

  std::string shape, gen_out;
  int gen_n = 40;
  double gen_eps = 0.5;
  auto* gen = app.add_subcommand("generate", "write a test mesh (Fig. 1: latlong-harmonic)");
  gen->add_option("SHAPE", shape,
                  "latlong-harmonic | latlong-sphere | latlong-ellipsoid | icosphere | cylinder")
      ->required();
  gen->add_option("OUT", gen_out, "output mesh")->required();
  gen->add_option("--n", gen_n,
                  "lat-long: n x n (ellipsoid: n x 2n); icosphere: subdivision level; cylinder: "
                  "segments per rim")
      ->capture_default_str();
  gen->add_option("--eps", gen_eps, "harmonic amplitude")->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help or the usage error
    return rc == 0 ? 0 : 2;
  }
  try {
    if (*run) return cmd_run(run_in, run_out, run_args);
    if (*gen) return cmd_generate(shape, gen_out, gen_n, gen_eps);
#if REMESH_WITH_SERVICE
    if (*submit)
      return cmd_submit(sub_in, sub_out, submit_args,
                        client_options(server, retries, timeout, token_file, tls_ca));
    if (*batch)
      return cmd_batch(batch_in, batch_out, batch_args, server, batch_format, batch_jobs,
                       batch_attempts, client_options(server, 0, timeout, token_file, tls_ca));
    if (*health) {
      remesh::client::RemeshClient c(client_options(server, 0, timeout, token_file, tls_ca));
      const std::string s = c.health();
      std::cout << s << "\n";
      return s == "SERVING" ? 0 : 1;
    }
    if (*info) {
      remesh::client::RemeshClient c(client_options(server, 0, timeout, token_file, tls_ca));
      std::cout << info_json(c.info()) << "\n";
      return 0;
    }
#else
    if (*submit || *batch || *health || *info)
      throw remesh::InvalidInput("this remesh-client was built without the service "
                                 "(REMESH_BUILD_SERVICE=OFF): only run and generate work");
#endif
  } catch (const std::exception& e) {
    cli::print_error(e);
    return 1;
  }
  return 2;
}

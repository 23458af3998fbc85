// remesh-client: the CLI (docs/ARCHITECTURE.md §5).
//   run IN OUT [job options]                in-process (core only)
//   submit IN OUT [--server H:P] [...]      through the gRPC service (REMESH_WITH_SERVICE)
//   batch IN_DIR|LIST OUT_DIR [--server TARGET] [--jobs N] [...]   a collection (client/batch.h)
//   health / info [--server H:P]
//   generate SHAPE OUT                      test meshes (latlong-harmonic, latlong-sphere, ...)
//   options [--json|--markdown]             the job options (pipeline::job_option_table())
// Exit codes: 0 ok, 1 the job or call failed (reason on one line on stderr), 2 bad usage.
// Built twice: remesh-client without gRPC (run, generate, options; a service command is
// handed to the other build, remesh-client-service, in the same directory, with the same
// arguments) and remesh-client-service with it (every command).
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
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
#include "core/util/allocator.h"
#include "core/report/report.h"
#include "core/shapes/feature_shapes.h"
#include "core/shapes/generators.h"
#include "core/shapes/reference_surfaces.h"
#include "core/util/parallel.h"
#include "core/util/errors.h"
#if REMESH_WITH_SERVICE
#include "client/batch.h"
#include "client/remesh_client.h"
#endif

namespace cli = remesh::cli;
namespace pipeline = remesh::pipeline;

namespace {

/// The job options' flags (derived from pipeline::job_option_table()) and the CLI's own.
struct JobArgs {
  struct Given {
    const pipeline::OptionSpec* spec;
    CLI::Option* option;
    std::string text;  ///< the value (flags: unused)
    bool flag = false;
  };
  std::deque<Given> options;  ///< stable addresses: CLI11 writes into `text` and `flag`
  bool quiet = false;
  std::string metrics_file;
  int draco_bits = 0;
  bool glb_plain = false;
  std::string report_file;
};

/// "--optimize,--optimize-iterations": the short flag first, as the help shows it.
std::string cli_names(const pipeline::OptionSpec& s) {
  const std::string long_flag = pipeline::option_long_flag(s);
  return s.flag.empty() ? long_flag : "--" + std::string(s.flag) + "," + long_flag;
}

std::string cli_help(const pipeline::OptionSpec& s) {
  std::string h(s.help);
  const std::string range = pipeline::option_range_text(s);
  const std::string def = pipeline::option_text(pipeline::get_option(pipeline::JobOptions{}, s));
  if (s.type == pipeline::OptionType::boolean)
    return def == "true" ? h + "; default true (" + pipeline::option_long_flag(s) + "=false: off)" : h;
  if (!range.empty()) h += "; " + range;
  if (!def.empty()) h += "; default " + def;
  return h;
}

void add_job_options(CLI::App* c, JobArgs& a) {
  for (const auto& spec : pipeline::job_option_table()) {
    auto& g = a.options.emplace_back(JobArgs::Given{&spec, nullptr, {}});
    g.option = spec.type == pipeline::OptionType::boolean
                   ? c->add_flag(cli_names(spec), g.flag, cli_help(spec))
                   : c->add_option(cli_names(spec), g.text, cli_help(spec));
    switch (spec.type) {
      case pipeline::OptionType::integer: g.option->type_name("INT"); break;
      case pipeline::OptionType::real: g.option->type_name("REAL"); break;
      case pipeline::OptionType::choice: g.option->type_name("NAME"); break;
      case pipeline::OptionType::pairs: g.option->type_name("FILE"); break;
      default: break;
    }
  }
  c->add_option("--metrics", a.metrics_file, "JSON Lines: one object per iteration, then summary");
  c->add_option("--draco-bits", a.draco_bits,
                 "Draco (.drc, .glb) output quantization bits (0 = lossless)");
  c->add_flag("--glb-plain", a.glb_plain, ".glb output without Draco compression");
  c->add_option("--report", a.report_file,
                "also write a self-contained HTML report (plots, histograms, 3D viewer)");
  c->add_flag("--quiet", a.quiet, "no progress on stderr");
}

/// The options given on the command line over the defaults, each checked by the table (the
/// same checks as the server's, so run and submit refuse the same values).
pipeline::JobOptions job_options(const JobArgs& a) {
  pipeline::JobOptions o;
  for (const auto& g : a.options) {
    if (g.option->count() == 0) continue;
    const std::string shown =
        g.spec->flag.empty() ? pipeline::option_long_flag(*g.spec) : "--" + std::string(g.spec->flag);
    if (g.spec->type == pipeline::OptionType::boolean)
      pipeline::set_option(o, *g.spec, g.flag, shown);
    else if (g.spec->type == pipeline::OptionType::pairs)
      pipeline::set_option(o, *g.spec, cli::read_feature_pairs(g.text), shown);
    else
      pipeline::set_option_text(o, *g.spec, g.text, shown);
  }
  return o;
}

remesh::io::EncodeOptions encode_options(const JobArgs& a) {
  remesh::io::EncodeOptions e;
  e.draco_quantization_bits = a.draco_bits;
  e.glb_draco = !a.glb_plain;
  return e;
}

int cmd_run(const std::string& in, const std::string& out, const JobArgs& a, int threads) {
  auto options = job_options(a);
  options.threads = threads;
  const auto target = cli::output_target(out, options);  // checks OUT before the work
  pipeline::validate_options(options);
  const remesh::DefaultThreads threads_scope(threads);  // reading and writing too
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

int cmd_options(bool json, bool markdown) {
  if (json && markdown) throw remesh::InvalidInput("options: give --json or --markdown, not both");
  if (json) {
    std::cout << pipeline::option_table_json() << "\n";
  } else if (markdown) {
    std::cout << pipeline::option_table_markdown();
  } else {
    for (const auto& s : pipeline::job_option_table()) {
      std::cout << "  " << cli_names(s) << "\n      " << cli_help(s) << "\n";
    }
  }
  return 0;
}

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

#if REMESH_SERVICE_BESIDE
/// A service command (submit, batch, health, info) goes to remesh-client-service beside this
/// program, which replaces this process with the same arguments; @return 1 (with the reason
/// on stderr) when it cannot be started, else does not return. Other commands: 0.
int hand_to_service(int argc, char** argv) {
  int i = 1;
  while (i < argc && argv[i][0] == '-') ++i;
  if (i == argc) return 0;
  const std::string cmd = argv[i];
  if (cmd != "submit" && cmd != "batch" && cmd != "health" && cmd != "info") return 0;
  std::string self(4096, '\0');
  const ssize_t n = readlink("/proc/self/exe", self.data(), self.size() - 1);
  self.resize(n > 0 ? static_cast<size_t>(n) : 0);
  const std::string dir = self.substr(0, self.rfind('/') + 1);
  const std::string service = (dir.empty() ? std::string("./") : dir) + "remesh-client-service";
  execv(service.c_str(), argv);
  std::fprintf(stderr, "remesh-client: %s needs %s (the client built with the service): %s\n",
               cmd.c_str(), service.c_str(), std::strerror(errno));
  return 1;
}
#endif

}  // namespace

int main(int argc, char** argv) {
  remesh::keep_freed_memory_for_reuse();  // run and batch execute jobs in this process
#if REMESH_SERVICE_BESIDE
  if (const int rc = hand_to_service(argc, argv)) return rc;
#endif
  CLI::App app{"remesh-client: high-order surface remeshing (in-process or through the service)"};
  app.require_subcommand(1);
  JobArgs run_args, submit_args;
  std::string run_in, run_out, sub_in, sub_out;

  auto* run = app.add_subcommand("run", "remesh IN into OUT in-process (no server needed)");
  run->add_option("IN", run_in, "input mesh (.obj .drc .ply .off .stl .glb .gltf)")->required();
  run->add_option("OUT", run_out, "output mesh (.obj .drc .ply .off .stl .glb; .msh .vtu refined)")
      ->required();
  add_job_options(run, run_args);
  int run_threads = 0;
  run->add_option("--threads", run_threads,
                  "threads to run on (0 = the hardware's; the output is the same for any)")
      ->capture_default_str();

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

  bool options_json = false, options_markdown = false;
  auto* options = app.add_subcommand("options", "the job options: flags, types, defaults, ranges");
  options->add_flag("--json", options_json, "as JSON (one object per option)");
  options->add_flag("--markdown", options_markdown, "as Markdown (docs/OPTIONS.md)");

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
    if (*run) return cmd_run(run_in, run_out, run_args, run_threads);
    if (*gen) return cmd_generate(shape, gen_out, gen_n, gen_eps);
    if (*options) return cmd_options(options_json, options_markdown);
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

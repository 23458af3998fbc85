#pragma once
/// @file options.h
/// The job options, defined once. `JobOptions` holds them; `job_option_table()` describes each
/// one (name, CLI flag, type, default, range, help). Everything else is derived from the table:
/// the CLI's flags and their help (client/main.cc), the range checks of validate_options(), the
/// conversion to and from the wire (server/proto_convert.cc, by field name through the proto's
/// descriptor), the report's option rows, `remesh-client options` and docs/OPTIONS.md; the
/// Python client takes its keywords from the proto's descriptor. Tests check that the table,
/// the proto's JobOptions fields, the CLI and the Python client agree (docs/ARCHITECTURE.md §5.1).
///
/// Adding an option: a JobOptions member, its table row (options.cpp), the proto field of the
/// same name, and its implementation.

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace remesh::pipeline {

enum class Projection { walf, linear, walton, none };
enum class RefineOrder { none, quadratic, cubic };
/// Which reconstruction the untangle (fold-free input), optimize and adapt stages put moved and
/// new points on (docs/ALGORITHMS.md §2.4).
/// input [ours, default]: the WALF (or faceted, for linear) reconstruction of the job's input,
///   built once, so errors do not accumulate over the iterations; after untangling a folded
///   input, that of the untangled mesh. Walton's projection always uses `iteration`.
/// iteration [paper]: the reconstruction of the mesh at the start of every outer iteration.
enum class ReferenceSurface { input, iteration };

/// What a job does. The defaults here are the job's defaults everywhere (CLI, service, Python);
/// the table in options.cpp documents each member.
struct JobOptions {
  int optimize_iterations = 0;
  bool untangle = false;
  bool adapt = false;
  double target_edge = 0;
  double target_edge_rel = 0;
  RefineOrder refine = RefineOrder::none;
  int degree = 2;
  Projection projection = Projection::walf;
  ReferenceSurface surface = ReferenceSurface::input;
  std::string reference;
  double evolve_time = 0;
  double evolve_dt = 0;
  int adapt_every = 5;
  /// Not a job option: the cap on the total iterations of all stages, set by whoever runs the
  /// job (the server's limit; the CLI's `run` keeps this default).
  int max_iterations = 1000;
  /// Not a job option: the threads the job runs on (0 = the hardware's), set by whoever runs
  /// it (the CLI's `run --threads`). The output does not depend on it.
  int threads = 0;
  bool repair = true;
  double feature_angle_deg = 60;
  std::vector<std::pair<int, int>> feature_edges;
  double tolerance = 0;
  double tolerance_rel = 0;
  double min_edge = 0;
  double max_edge = 0;
  double gradation = 1.5;
  bool guard_intersections = true;
  double tip_defect_deg = 0;
  bool keep_attributes = true;  ///< the option `attributes`: keep | drop
};

/// The kinds of option values. `choice` is one of a list of names (an enum, or on/off);
/// `pairs` is a list of vertex index pairs.
enum class OptionType { boolean, integer, real, text, choice, pairs };

using IndexPairs = std::vector<std::pair<int, int>>;
/// An option's value: bool (boolean), long long (integer), double (real), std::string (text and
/// choice: the choice's name), IndexPairs (pairs).
using OptionValue = std::variant<bool, long long, double, std::string, IndexPairs>;

/// One job option.
struct OptionSpec {
  std::string_view name;  ///< snake_case: the proto field, the Python keyword, --name-with-dashes
  std::string_view flag;  ///< the CLI's short flag without "--" ("" = only --name-with-dashes)
  OptionType type;
  std::string_view help;  ///< one sentence; the range and default are added where shown
  /// integer/real: the allowed range (inclusive; `above_min`: exclusive at min); a value of 0
  /// outside it is still allowed when `zero_means` is set ("none", "automatic", ...).
  std::optional<double> min, max;
  bool above_min = false;
  std::string_view zero_means;
  std::vector<std::string_view> choices;  ///< choice: the names, in the enum's order
  OptionValue (*get)(const JobOptions&);
  void (*put)(JobOptions&, const OptionValue&);  ///< unchecked; set_option() checks
};

/// Every job option, in the proto's field order.
std::span<const OptionSpec> job_option_table();
/// The option named `name` (its snake_case name or its CLI flag); nullptr if none.
const OptionSpec* find_option(std::string_view name);

/// --name-with-dashes.
std::string option_long_flag(const OptionSpec& spec);

/// Sets an option after checking its type and range.
/// @throws InvalidInput "<name>: <value> is out of range (<range>)" or naming the wrong type;
///         <name> is `shown_as` when given (the CLI's flag), else the option's name.
void set_option(JobOptions& options, const OptionSpec& spec, const OptionValue& value,
                std::string_view shown_as = {});
/// Sets an option from text (the CLI's and a query string's form: "true"/"false"/"on"/"off" for
/// booleans, a number, a choice's name; pairs: "a b, c d, ..."). @throws InvalidInput.
void set_option_text(JobOptions& options, const OptionSpec& spec, std::string_view text,
                     std::string_view shown_as = {});
OptionValue get_option(const JobOptions& options, const OptionSpec& spec);
/// The value as text, in set_option_text()'s form (reals with up to 17 significant digits).
std::string option_text(const OptionValue& value);
/// "1..6", ">= 0", "> 1", "0 (none) or 0.001..1000", "walf | linear | walton | none", ...
std::string option_range_text(const OptionSpec& spec);
/// The table as JSON: [{"name", "flags", "type", "default", "min", "max", "choices", "help"}].
std::string option_table_json();
/// The table as a Markdown document (docs/OPTIONS.md is this text).
std::string option_table_markdown();

Projection parse_projection(std::string_view s);   ///< @throws InvalidInput naming "projection"
std::string_view projection_name(Projection p);
RefineOrder parse_refine(std::string_view s);      ///< "" = none; @throws InvalidInput naming "refine"
ReferenceSurface parse_surface(std::string_view s);  ///< @throws InvalidInput naming "surface"
std::string_view surface_name(ReferenceSurface s);

/// Whether the job runs the adapt stage (adapt, or a tolerance).
inline bool adapts(const JobOptions& o) { return o.adapt || o.tolerance > 0 || o.tolerance_rel > 0; }

/// Checks every option (the table's ranges, then the rules between options, and max_iterations);
/// @throws InvalidInput naming the parameter and the allowed range.
void validate_options(const JobOptions& options);

}  // namespace remesh::pipeline

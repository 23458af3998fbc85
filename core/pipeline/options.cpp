// The job options' table (options.h) and the checks derived from it.
#include "core/pipeline/options.h"

#include <array>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <string>
#include <type_traits>
#include <utility>

#include "core/shapes/implicit_surface.h"
#include "core/util/errors.h"
#include "core/util/json.h"

namespace remesh::pipeline {
namespace {

constexpr std::array<std::string_view, 4> kProjections{"walf", "linear", "walton", "none"};
constexpr std::array<std::string_view, 3> kRefineOrders{"none", "quadratic", "cubic"};
constexpr std::array<std::string_view, 2> kSurfaces{"input", "iteration"};
constexpr std::array<std::string_view, 2> kOnOff{"on", "off"};
constexpr std::array<std::string_view, 2> kKeepDrop{"keep", "drop"};

constexpr const auto& names_of(Projection) { return kProjections; }
constexpr const auto& names_of(RefineOrder) { return kRefineOrders; }
constexpr const auto& names_of(ReferenceSurface) { return kSurfaces; }

template <class E>
std::optional<E> enum_of(std::string_view name) {
  const auto& names = names_of(E{});
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

/// The value of member M as an OptionValue (enums by name).
template <auto M>
OptionValue get_member(const JobOptions& o) {
  const auto& v = o.*M;
  using T = std::remove_cvref_t<decltype(v)>;
  if constexpr (std::is_enum_v<T>)
    return std::string(names_of(v)[static_cast<size_t>(v)]);
  else if constexpr (std::is_same_v<T, int>)
    return static_cast<long long>(v);
  else
    return v;
}

/// Stores an OptionValue of the member's type in member M (set_option() has checked it).
template <auto M>
void put_member(JobOptions& o, const OptionValue& value) {
  auto& v = o.*M;
  using T = std::remove_cvref_t<decltype(v)>;
  if constexpr (std::is_enum_v<T>)
    v = enum_of<T>(std::get<std::string>(value)).value_or(T{});
  else if constexpr (std::is_same_v<T, int>)
    v = static_cast<int>(std::get<long long>(value));
  else
    v = std::get<T>(value);
}

std::vector<std::string_view> list(std::span<const std::string_view> names) {
  return {names.begin(), names.end()};
}

struct Range {
  std::optional<double> min, max;
  bool above_min = false;
  std::string_view zero_means;
};

template <auto M>
OptionSpec row(std::string_view name, std::string_view flag, OptionType type,
               std::string_view help, Range range = {}) {
  OptionSpec s{.name = name, .flag = flag, .type = type, .help = help, .min = range.min,
               .max = range.max, .above_min = range.above_min, .zero_means = range.zero_means,
               .choices = {}, .get = &get_member<M>, .put = &put_member<M>};
  using T = std::remove_cvref_t<decltype(JobOptions{}.*M)>;
  if constexpr (std::is_enum_v<T>) s.choices = list(names_of(T{}));
  return s;
}

using enum OptionType;

// In the proto's field order (proto/remesh/v1/remesh.proto, message JobOptions).
const std::vector<OptionSpec> kTable = [] {
  std::vector<OptionSpec> t;
  t.push_back(row<&JobOptions::optimize_iterations>(
      "optimize_iterations", "optimize", integer,
      "outer iterations of variational optimization with edge flips (0 = no optimize stage)",
      {.min = 0}));
  t.push_back(row<&JobOptions::untangle>(
      "untangle", "", boolean, "force the untangle stage (it also runs when folds are found)"));
  t.push_back(row<&JobOptions::adapt>(
      "adapt", "", boolean, "split/collapse towards target_edge or target_edge_rel"));
  t.push_back(row<&JobOptions::target_edge>("target_edge", "", real,
                                            "absolute target edge length of the adapt stage",
                                            {.min = 0, .zero_means = "none"}));
  t.push_back(row<&JobOptions::target_edge_rel>(
      "target_edge_rel", "", real, "target edge length as a factor of the input's mean edge",
      {.min = 1e-3, .max = 1e3, .zero_means = "none"}));
  t.push_back(row<&JobOptions::refine>(
      "refine", "", choice, "high-order output: 6- or 10-node triangles (.msh or .vtu output)"));
  t.push_back(row<&JobOptions::degree>("degree", "", integer, "fitting degree d",
                                       {.min = 1, .max = 6}));
  t.push_back(row<&JobOptions::projection>(
      "projection", "", choice,
      "what moved and new points are put on: the WALF reconstruction, the faceted input, "
      "Walton's cubic patches, or nothing"));
  t.push_back(row<&JobOptions::reference>(
      "reference", "", text,
      "analytic reference surface for accuracy metrics: sphere:r=1 | torus:R=1,r=0.3 | "
      "ellipsoid:a=1,b=2,c=3 | harmonic:eps=0.5 | cylinder:r=1,L=1 (empty = none)"));
  t.push_back(row<&JobOptions::evolve_time>("evolve_time", "evolve", real,
                                            "mean-curvature flow end time (0 = no evolve stage)",
                                            {.min = 0}));
  t.push_back(row<&JobOptions::evolve_dt>("evolve_dt", "dt", real,
                                          "mean-curvature flow time step",
                                          {.min = 0, .zero_means = "automatic"}));
  t.push_back(row<&JobOptions::adapt_every>(
      "adapt_every", "", integer, "evolve: adapt and optimize every K time steps", {.min = 1}));
  t.push_back(row<&JobOptions::surface>(
      "surface", "", choice,
      "put points on the reconstruction of the input (built once) or of every iteration"));
  OptionSpec repair{
      .name = "repair", .flag = "", .type = choice,
      .help = "repair the input first (welding, duplicate and zero-area faces, orientation, "
              "non-manifold edges and vertices) or refuse what needs it",
      .min = {}, .max = {}, .above_min = false, .zero_means = {}, .choices = list(kOnOff),
      .get = [](const JobOptions& o) -> OptionValue { return std::string(o.repair ? "on" : "off"); },
      .put = [](JobOptions& o, const OptionValue& v) { o.repair = std::get<std::string>(v) == "on"; }};
  t.push_back(std::move(repair));
  t.push_back(row<&JobOptions::feature_angle_deg>(
      "feature_angle_deg", "feature-angle", real,
      "creases: interior edges whose faces turn by more than this many degrees (0 = only "
      "explicit and boundary features)",
      {.min = 0, .max = 180}));
  t.push_back(row<&JobOptions::feature_edges>(
      "feature_edges", "features", pairs,
      "explicit feature edges: pairs of 0-based vertex indices of the input (the CLI reads a "
      "text file, one pair per line; OBJ inputs may also carry `l` polylines)"));
  t.push_back(row<&JobOptions::tolerance>(
      "tolerance", "", real,
      "error-driven sizing: adapt so that the triangles are within this distance of the surface "
      "(the local edge from the curvature; turns the adapt stage on)",
      {.min = 0, .zero_means = "none"}));
  t.push_back(row<&JobOptions::tolerance_rel>(
      "tolerance_rel", "", real, "the same, as a factor of the bounding-box diagonal",
      {.min = 0, .max = 0.1, .zero_means = "none"}));
  t.push_back(row<&JobOptions::min_edge>("min_edge", "", real, "sizing: smallest target edge",
                                         {.min = 0, .zero_means = "1e-3 x the diagonal"}));
  t.push_back(row<&JobOptions::max_edge>("max_edge", "", real, "sizing: largest target edge",
                                         {.min = 0, .zero_means = "0.2 x the diagonal"}));
  t.push_back(row<&JobOptions::gradation>(
      "gradation", "", real,
      "sizing: neighbouring target edges grow by at most (gradation - 1) x their distance",
      {.min = 1, .above_min = true}));
  t.push_back(row<&JobOptions::guard_intersections>(
      "guard_intersections", "", boolean,
      "refuse every flip and vertex move that would make two triangles intersect (exact "
      "predicates); false skips the check (faster, for output that no volume mesher or "
      "simulation needs)"));
  t.push_back(row<&JobOptions::tip_defect_deg>(
      "tip_defect_deg", "", real,
      "keep sharp tips: a vertex where the surface's angle defect within half a mean edge is "
      "over this many degrees (150: a cone of half-angle under 36 deg) stays where it is; "
      "closer to the input's tips, at the cost of the angles there",
      {.min = 0, .max = 720, .zero_means = "none"}));
  OptionSpec attributes{
      .name = "attributes", .flag = "", .type = choice,
      .help = "the input's per-vertex colours, texture coordinates and normals: carried to the "
              "output at the order of the surface fit (each moved or new vertex gets the "
              "values of a local fit of the field), or dropped",
      .min = {}, .max = {}, .above_min = false, .zero_means = {}, .choices = list(kKeepDrop),
      .get = [](const JobOptions& o) -> OptionValue {
        return std::string(o.keep_attributes ? "keep" : "drop");
      },
      .put = [](JobOptions& o, const OptionValue& v) {
        o.keep_attributes = std::get<std::string>(v) == "keep";
      }};
  t.push_back(std::move(attributes));
  return t;
}();

std::string num_text(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return {buf, r.ptr};
}

/// "name" or "name (--flag)" for messages.
std::string label(const OptionSpec& s) {
  return s.flag.empty() ? std::string(s.name) : std::string(s.name) + " (--" + std::string(s.flag) + ")";
}

std::string_view type_name(OptionType t) {
  switch (t) {
    case boolean: return "bool";
    case integer: return "int";
    case real: return "real";
    case text: return "text";
    case choice: return "choice";
    case pairs: return "pairs";
  }
  return "?";
}

/// Whether `value` has the variant alternative of the option's type (integers also for reals).
bool type_matches(OptionType t, const OptionValue& v) {
  switch (t) {
    case boolean: return std::holds_alternative<bool>(v);
    case integer: return std::holds_alternative<long long>(v);
    case real: return std::holds_alternative<double>(v) || std::holds_alternative<long long>(v);
    case text:
    case choice: return std::holds_alternative<std::string>(v);
    case pairs: return std::holds_alternative<IndexPairs>(v);
  }
  return false;
}

/// The checked value, or a throw naming the option.
OptionValue checked(const OptionSpec& s, OptionValue v, std::string_view shown_as = {}) {
  const std::string who = shown_as.empty() ? label(s) : std::string(shown_as);
  if (!type_matches(s.type, v))
    throw InvalidInput(who + ": expected a value of type " + std::string(type_name(s.type)));
  if (s.type == real && std::holds_alternative<long long>(v))
    v = static_cast<double>(std::get<long long>(v));
  const auto out_of_range = [&](const std::string& shown) {
    throw InvalidInput(who + ": " + shown + " is out of range (" + option_range_text(s) + ")");
  };
  if (s.type == integer || s.type == real) {
    const double x = s.type == integer ? static_cast<double>(std::get<long long>(v))
                                       : std::get<double>(v);
    const std::string shown = option_text(v);
    if (!std::isfinite(x)) out_of_range(shown);
    const bool zero_ok = x == 0 && !s.zero_means.empty();
    if (!zero_ok) {
      if (s.min && (x < *s.min || (s.above_min && x == *s.min))) out_of_range(shown);
      if (s.max && x > *s.max) out_of_range(shown);
    }
    if (s.type == integer && (x < INT_MIN || x > INT_MAX)) out_of_range(shown);
  }
  if (s.type == choice) {
    const auto& name = std::get<std::string>(v);
    bool known = false;
    for (const auto c : s.choices) known = known || c == name;
    if (!known)
      throw InvalidInput(who + ": unknown value '" + name + "' (expected " +
                         option_range_text(s) + ")");
  }
  if (s.type == pairs)
    for (const auto& [a, b] : std::get<IndexPairs>(v))
      if (a < 0 || b < 0 || a == b)
        throw InvalidInput(who + ": (" + std::to_string(a) + ", " + std::to_string(b) +
                           ") is not a pair of two vertex indices");
  return v;
}

template <class T>
bool parse_number(std::string_view text, T& out) {
  const char* end = text.data() + text.size();
  const auto r = std::from_chars(text.data(), end, out);
  return r.ec == std::errc{} && r.ptr == end;
}

IndexPairs parse_pairs(const std::string& who, std::string_view text) {
  IndexPairs out;
  size_t i = 0;
  while (i < text.size()) {
    const size_t comma = std::min(text.find(',', i), text.size());
    std::string_view item = text.substr(i, comma - i);
    i = comma + 1;
    const auto b = item.find_first_not_of(' ');
    if (b == std::string_view::npos) continue;
    item = item.substr(b, item.find_last_not_of(' ') - b + 1);
    const auto space = item.find(' ');
    long long a = 0, c = 0;
    if (space == std::string_view::npos || !parse_number(item.substr(0, space), a) ||
        !parse_number(item.substr(item.find_first_not_of(' ', space)), c) || a > INT_MAX ||
        c > INT_MAX)
      throw InvalidInput(who + ": '" + std::string(item) + "' is not a pair of vertex indices");
    out.emplace_back(static_cast<int>(a), static_cast<int>(c));
  }
  return out;
}

template <class E>
E parse_enum(std::string_view option, std::string_view s) {
  const OptionSpec* spec = find_option(option);
  if (auto e = enum_of<E>(s)) return *e;
  throw InvalidInput(std::string(option) + ": unknown value '" + std::string(s) + "' (expected " +
                     option_range_text(*spec) + ")");
}

}  // namespace

std::span<const OptionSpec> job_option_table() { return kTable; }

const OptionSpec* find_option(std::string_view name) {
  for (const auto& s : kTable)
    if (s.name == name || (!s.flag.empty() && s.flag == name)) return &s;
  return nullptr;
}

std::string option_long_flag(const OptionSpec& spec) {
  std::string f = "--" + std::string(spec.name);
  for (char& c : f)
    if (c == '_') c = '-';
  return f;
}

void set_option(JobOptions& options, const OptionSpec& spec, const OptionValue& value,
                std::string_view shown_as) {
  spec.put(options, checked(spec, value, shown_as));
}

void set_option_text(JobOptions& options, const OptionSpec& spec, std::string_view text,
                     std::string_view shown_as) {
  const std::string name = shown_as.empty() ? label(spec) : std::string(shown_as);
  const auto bad = [&](std::string_view what) {
    throw InvalidInput(name + ": '" + std::string(text) + "' is not " + std::string(what));
  };
  switch (spec.type) {
    case boolean:
      if (text == "true" || text == "on" || text == "yes" || text == "1")
        return set_option(options, spec, true, shown_as);
      if (text == "false" || text == "off" || text == "no" || text == "0")
        return set_option(options, spec, false, shown_as);
      return bad("true or false");
    case integer: {
      long long v = 0;
      if (!parse_number(text, v)) bad("an integer");
      return set_option(options, spec, v, shown_as);
    }
    case real: {
      double v = 0;
      if (!parse_number(text, v)) bad("a number");
      return set_option(options, spec, v, shown_as);
    }
    case OptionType::text:
    case choice: return set_option(options, spec, std::string(text), shown_as);
    case pairs: return set_option(options, spec, parse_pairs(name, text), shown_as);
  }
}

OptionValue get_option(const JobOptions& options, const OptionSpec& spec) {
  return spec.get(options);
}

std::string option_text(const OptionValue& value) {
  return std::visit(
      [](const auto& v) -> std::string {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
        else if constexpr (std::is_same_v<T, long long>) return std::to_string(v);
        else if constexpr (std::is_same_v<T, double>) return num_text(v);
        else if constexpr (std::is_same_v<T, std::string>) return v;
        else {
          std::string r;
          for (const auto& [a, b] : v)
            r += (r.empty() ? "" : ", ") + std::to_string(a) + " " + std::to_string(b);
          return r;
        }
      },
      value);
}

std::string option_range_text(const OptionSpec& s) {
  if (s.type == choice) {
    std::string r;
    for (const auto c : s.choices) r += (r.empty() ? "" : " | ") + std::string(c);
    return r;
  }
  if (s.type != integer && s.type != real) return "";
  std::string r;
  if (s.min && s.max) {
    r = num_text(*s.min) + ".." + num_text(*s.max);
  } else if (s.min) {
    r = (s.above_min ? "> " : ">= ") + num_text(*s.min);
  } else if (s.max) {
    r = "<= " + num_text(*s.max);
  }
  if (!s.zero_means.empty() && (!s.min || *s.min > 0 || s.above_min))
    r = "0 (" + std::string(s.zero_means) + ") or " + r;
  else if (!s.zero_means.empty())
    r += "; 0 = " + std::string(s.zero_means);
  return r;
}

std::string option_table_json() {
  const JobOptions defaults;
  std::string j = "[";
  for (const auto& s : kTable) {
    if (j.size() > 1) j += ",";
    j += "{\"name\":" + json_quote(s.name) + ",\"flags\":[" + json_quote(option_long_flag(s));
    if (!s.flag.empty()) j += "," + json_quote("--" + std::string(s.flag));
    j += "],\"type\":" + json_quote(type_name(s.type)) + ",\"default\":";
    const auto d = get_option(defaults, s);
    if (std::holds_alternative<bool>(d)) j += std::get<bool>(d) ? "true" : "false";
    else if (std::holds_alternative<long long>(d) || std::holds_alternative<double>(d))
      j += option_text(d);
    else if (std::holds_alternative<std::string>(d)) j += json_quote(std::get<std::string>(d));
    else j += "[]";
    j += ",\"min\":" + (s.min ? num_text(*s.min) : std::string("null"));
    j += ",\"max\":" + (s.max ? num_text(*s.max) : std::string("null"));
    j += std::string(",\"above_min\":") + (s.above_min ? "true" : "false");
    j += ",\"zero_means\":" + (s.zero_means.empty() ? std::string("null") : json_quote(s.zero_means));
    j += ",\"choices\":[";
    for (size_t i = 0; i < s.choices.size(); ++i) {
      if (i) j += ",";
      j += json_quote(s.choices[i]);
    }
    j += "],\"help\":" + json_quote(s.help) + "}";
  }
  return j + "]";
}

std::string option_table_markdown() {
  const JobOptions defaults;
  std::string m =
      "# Job options\n\n"
      "Generated from the table in `core/pipeline/options.cpp` by `remesh-client options "
      "--markdown`;\na test checks that this file is current. Each option has the same name "
      "as a field of the\nproto's `JobOptions` (`proto/remesh/v1/remesh.proto`), as a keyword "
      "of the Python client,\nand as a CLI flag with dashes (`--target-edge-rel`); some also "
      "have a short CLI flag.\nAn option that is not given keeps its default.\n\n"
      "| option | CLI | type | default | allowed | what it does |\n"
      "|---|---|---|---|---|---|\n";
  for (const auto& s : kTable) {
    std::string flags = "`";
    flags.append(option_long_flag(s)).append("`");
    if (!s.flag.empty()) flags.append(" `--").append(s.flag).append("`");
    std::string d = option_text(get_option(defaults, s));
    if (d.empty()) d = s.type == pairs ? "none" : "\"\"";
    m += "| `" + std::string(s.name) + "` | " + flags + " | " + std::string(type_name(s.type)) +
         " | " + d + " | " + option_range_text(s) + " | " + std::string(s.help) + " |\n";
  }
  return m;
}

Projection parse_projection(std::string_view s) { return parse_enum<Projection>("projection", s); }
std::string_view projection_name(Projection p) { return kProjections[static_cast<size_t>(p)]; }
ReferenceSurface parse_surface(std::string_view s) {
  return parse_enum<ReferenceSurface>("surface", s);
}
std::string_view surface_name(ReferenceSurface s) { return kSurfaces[static_cast<size_t>(s)]; }
RefineOrder parse_refine(std::string_view s) {
  return s.empty() ? RefineOrder::none : parse_enum<RefineOrder>("refine", s);
}

void validate_options(const JobOptions& o) {
  for (const auto& s : kTable) (void)checked(s, get_option(o, s));
  auto fail = [](const std::string& m) { throw InvalidInput(m); };
  if (o.max_iterations < 1) fail("max_iterations: must be at least 1");
  if (o.threads < 0 || o.threads > 256) fail("threads: must be 0 (the hardware's) to 256");
  if (o.optimize_iterations > o.max_iterations)
    fail("optimize_iterations (--optimize): " + std::to_string(o.optimize_iterations) +
         " iterations exceed the limit of " + std::to_string(o.max_iterations));
  if (o.target_edge > 0 && o.target_edge_rel > 0)
    fail("target_edge and target_edge_rel: give only one of them");
  if (o.tolerance > 0 && o.tolerance_rel > 0)
    fail("tolerance and tolerance_rel: give only one of them");
  if (o.min_edge > 0 && o.max_edge > 0 && o.min_edge > o.max_edge)
    fail("min_edge: " + num_text(o.min_edge) + " exceeds max_edge " + num_text(o.max_edge));
  const bool sizing = o.tolerance > 0 || o.tolerance_rel > 0;
  if (sizing && (o.target_edge > 0 || o.target_edge_rel > 0))
    fail("tolerance: give a tolerance or a target edge (target_edge, target_edge_rel), not both");
  if (sizing && o.evolve_time > 0)
    fail("tolerance: error-driven sizing is not available with evolve (the surface moves)");
  if (o.adapt && !sizing && o.target_edge == 0 && o.target_edge_rel == 0)
    fail("adapt: needs target_edge, target_edge_rel or a tolerance");
  if (!o.reference.empty()) (void)shapes::parse_reference(o.reference);  // names the bad part
}

}  // namespace remesh::pipeline

// The job options' table (core/pipeline/options.h): every row consistent with JobOptions'
// defaults, its range enforced by set_option() and validate_options() with the option named,
// and its text form round-tripping.
#include "core/pipeline/options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "core/util/errors.h"

namespace remesh::pipeline {
namespace {

/// The message of the InvalidInput that `f` throws ("" if none).
template <class F>
std::string refusal(F&& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(JobOptionTable, NamesAndFlagsAreUniqueAndFound) {
  std::set<std::string> seen;
  for (const auto& s : job_option_table()) {
    EXPECT_TRUE(seen.insert(std::string(s.name)).second) << s.name;
    if (!s.flag.empty()) {
      EXPECT_TRUE(seen.insert(std::string(s.flag)).second) << s.flag;
    }
    EXPECT_EQ(find_option(s.name), &s);
    if (!s.flag.empty()) {
      EXPECT_EQ(find_option(s.flag), &s);
    }
    EXPECT_FALSE(s.help.empty()) << s.name;
    EXPECT_EQ(s.choices.empty(), s.type != OptionType::choice) << s.name;
  }
  EXPECT_EQ(find_option("no_such_option"), nullptr);
  EXPECT_GE(job_option_table().size(), 21u);
}

TEST(JobOptionTable, DefaultsAreValidAndSurviveTheirTextForm) {
  const JobOptions defaults;
  EXPECT_NO_THROW(validate_options(defaults));
  for (const auto& s : job_option_table()) {
    const auto v = get_option(defaults, s);
    JobOptions o;
    EXPECT_NO_THROW(set_option(o, s, v)) << s.name;
    if (s.type == OptionType::text && option_text(v).empty()) continue;
    JobOptions t;
    EXPECT_NO_THROW(set_option_text(t, s, option_text(v))) << s.name << " = " << option_text(v);
    EXPECT_EQ(get_option(t, s), v) << s.name;
  }
}

TEST(JobOptionTable, EveryOptionIsSettable) {
  for (const auto& s : job_option_table()) {
    JobOptions o;
    OptionValue v;
    switch (s.type) {
      case OptionType::boolean: v = !std::get<bool>(get_option(o, s)); break;
      case OptionType::integer: v = static_cast<long long>(s.max ? *s.max : *s.min + 3); break;
      case OptionType::real: v = s.max ? *s.max : *s.min + 0.25; break;
      case OptionType::text: v = std::string("sphere:r=2"); break;
      case OptionType::choice: v = std::string(s.choices.back()); break;
      case OptionType::pairs: v = IndexPairs{{0, 1}, {1, 2}}; break;
    }
    ASSERT_NE(get_option(o, s), v) << s.name << ": the test value is the default";
    set_option(o, s, v);
    EXPECT_EQ(get_option(o, s), v) << s.name;
    JobOptions t;
    set_option_text(t, s, option_text(v));
    EXPECT_EQ(get_option(t, s), v) << s.name << " from '" << option_text(v) << "'";
  }
}

TEST(JobOptionTable, RangesAreEnforcedNamingTheOption) {
  for (const auto& s : job_option_table()) {
    if (s.type != OptionType::integer && s.type != OptionType::real) continue;
    const bool integer = s.type == OptionType::integer;
    const auto value = [&](double x) -> OptionValue {
      if (integer) return static_cast<long long>(x);
      return x;
    };
    const auto refused = [&](double x) {
      JobOptions o;
      const std::string m = refusal([&] { set_option(o, s, value(x)); });
      JobOptions direct;
      s.put(direct, value(x));  // past the table's check: validate_options must refuse it too
      const std::string m2 = refusal([&] { validate_options(direct); });
      return m.find(s.name) != std::string::npos && m.find("out of range") != std::string::npos &&
             m2.find(s.name) != std::string::npos;
    };
    if (s.min) {
      const double below = integer ? *s.min - 1 : *s.min - 1e-9 * std::max(1.0, std::abs(*s.min));
      if (below != 0 || s.zero_means.empty()) {
        EXPECT_TRUE(refused(below)) << s.name << " " << below;
      }
      if (s.above_min) {
        EXPECT_TRUE(refused(*s.min)) << s.name << " at its exclusive minimum";
      }
    }
    if (s.max) {
      EXPECT_TRUE(refused(integer ? *s.max + 1 : *s.max * (1 + 1e-9))) << s.name;
    }
    if (!integer) {
      EXPECT_TRUE(refused(std::numeric_limits<double>::infinity())) << s.name;
      EXPECT_TRUE(refused(std::numeric_limits<double>::quiet_NaN())) << s.name;
    }
    if (!s.zero_means.empty()) {
      JobOptions o;
      EXPECT_NO_THROW(set_option(o, s, value(0))) << s.name << ": 0 means " << s.zero_means;
    }
  }
}

TEST(JobOptionTable, WrongTypesAndNamesAreRefused) {
  JobOptions o;
  const auto& degree = *find_option("degree");
  EXPECT_NE(refusal([&] { set_option(o, degree, 2.5); }).find("degree"), std::string::npos);
  EXPECT_NE(refusal([&] { set_option_text(o, degree, "2.5"); }).find("not an integer"),
            std::string::npos);
  EXPECT_NE(refusal([&] { set_option_text(o, degree, "9", "--degree"); }).find("--degree: 9 is out of range (1..6)"),
            std::string::npos);
  const auto& projection = *find_option("projection");
  EXPECT_NE(refusal([&] { set_option_text(o, projection, "cubic"); })
                .find("walf | linear | walton | none"),
            std::string::npos);
  EXPECT_NE(refusal([&] { set_option_text(o, *find_option("untangle"), "maybe"); }).find("untangle"),
            std::string::npos);
  EXPECT_NE(refusal([&] { set_option_text(o, *find_option("features"), "1 2, 3"); })
                .find("feature_edges"),
            std::string::npos);
  EXPECT_NE(refusal([&] { set_option(o, *find_option("features"), IndexPairs{{4, 4}}); })
                .find("(4, 4)"),
            std::string::npos);
}

TEST(JobOptionTable, RulesBetweenOptionsStay) {
  EXPECT_NE(refusal([] { validate_options({.adapt = true}); }).find("adapt"), std::string::npos);
  EXPECT_NE(refusal([] { validate_options({.target_edge = 0.1, .target_edge_rel = 1}); })
                .find("only one"),
            std::string::npos);
  EXPECT_NE(refusal([] { validate_options({.optimize_iterations = 5, .max_iterations = 4}); })
                .find("limit"),
            std::string::npos);
  EXPECT_NE(refusal([] { validate_options({.reference = "cube:a=1"}); }).find("cube"),
            std::string::npos);
}

TEST(JobOptionTable, JsonAndMarkdownListEveryOption) {
  const std::string json = option_table_json();
  const std::string md = option_table_markdown();
  for (const auto& s : job_option_table()) {
    EXPECT_NE(json.find("\"name\":\"" + std::string(s.name) + "\""), std::string::npos) << s.name;
    EXPECT_NE(md.find("| `" + std::string(s.name) + "` |"), std::string::npos) << s.name;
  }
  EXPECT_EQ(json.front(), '[');
  EXPECT_EQ(json.back(), ']');
}

}  // namespace
}  // namespace remesh::pipeline

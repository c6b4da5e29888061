// decode_param: one YAML value against one ParamSpec, table-driven over every parameter type.
#include <cmath>
#include <optional>

#include <gtest/gtest.h>

#include "pipeline_test_util.hpp"

namespace visionpipe::test {
namespace {

// One field of every type, declared the way stages declare theirs.
struct AllTypes {
  bool flag = false;
  int count = 3;
  double ratio = 0.5;
  double anything = 0.0;
  std::string text;
  std::string mode = "fast";
  std::string input;
  std::string output = "report.json";
  std::vector<int> sizes;
  std::vector<double> weights;
  std::vector<std::string> names;
  std::vector<std::string> files{"default.png"};
  static void declare(ParamBinder<AllTypes>& b) {
    b.field("flag", &AllTypes::flag, "a switch");
    b.field("count", &AllTypes::count, "odd count").range(1, 10).check(checks::odd());
    b.field("ratio", &AllTypes::ratio, "a fraction").range(0, 1);
    b.field("anything", &AllTypes::anything, "unbounded");
    b.field("text", &AllTypes::text, "free text");
    b.field("mode", &AllTypes::mode, "a choice").choices({"fast", "slow", "exact"});
    b.field("input", &AllTypes::input, "input file").path();
    b.field("output", &AllTypes::output, "output file").output_path();
    b.field("sizes", &AllTypes::sizes, "sizes").range(1, 100);
    b.field("weights", &AllTypes::weights, "weights").range(0, 1);
    b.field("names", &AllTypes::names, "names");
    b.field("files", &AllTypes::files, "input files").path();
  }
};

const ParamSpec& spec_of(const std::string& name) {
  static const auto binder = [] {
    ParamBinder<AllTypes> b;
    AllTypes::declare(b);
    return b;
  }();
  for (const auto& s : binder.specs())
    if (s.name == name) return s;
  throw std::runtime_error("no spec " + name);
}

const std::filesystem::path kBaseDir = "/data/pipelines";
const std::filesystem::path kOutputDir = "/out";

struct DecodeCase {
  std::string name;
  std::string param;
  std::string yaml;
  std::optional<ParamValue> value;  // expected on success
  std::string kind;                 // expected on failure
  std::string message;
};

DecodeCase ok(std::string name, std::string param, std::string yaml, ParamValue value) {
  return {std::move(name), std::move(param), std::move(yaml), std::move(value), "", ""};
}
DecodeCase fails(std::string name, std::string param, std::string yaml, std::string kind, std::string message) {
  return {std::move(name), std::move(param), std::move(yaml), std::nullopt, std::move(kind), std::move(message)};
}

using I = std::int64_t;
using Ints = std::vector<std::int64_t>;
using Doubles = std::vector<double>;
using Strings = std::vector<std::string>;
const std::string kWrong = core::kind::kWrongType;
const std::string kRange = core::kind::kOutOfRange;

const DecodeCase kCases[] = {
    ok("bool_true", "flag", "true", true),
    ok("bool_capital_false", "flag", "False", false),
    fails("bool_yes", "flag", "yes", kWrong, "expected bool (true or false), got yes"),
    fails("bool_one", "flag", "1", kWrong, "expected bool (true or false), got 1"),
    fails("bool_quoted", "flag", "'true'", kWrong, "expected bool (true or false), got text \"true\""),
    ok("int", "count", "7", I{7}),
    ok("int_plus_sign", "count", "+5", I{5}),
    ok("int_hex", "count", "0x9", I{9}),
    fails("int_from_float", "count", "3.5", kWrong, "expected int, got 3.5"),
    fails("int_from_exponent", "count", "1e3", kWrong, "expected int, got 1e3"),
    fails("int_quoted", "count", "\"5\"", kWrong, "expected int, got text \"5\""),
    fails("int_above_max", "count", "12", kRange, "must be in [1, 10], got 12"),
    fails("int_below_min", "count", "-1", kRange, "must be in [1, 10], got -1"),
    fails("int_check", "count", "4", kRange, "must be odd, got 4"),
    fails("int_from_map", "count", "{a: 1}", kWrong, "expected int, got a mapping"),
    fails("int_from_list", "count", "[1]", kWrong, "expected int, got a list"),
    fails("int_from_null", "count", "~", kWrong, "expected int, got nothing (null)"),
    fails("int_overflow", "count", "99999999999999999999", kRange,
          "value 99999999999999999999 does not fit in a 64-bit int"),
    ok("int_bounds_inclusive", "count", "1", I{1}),
    ok("double_from_int", "ratio", "1", 1.0),
    ok("double", "ratio", "0.25", 0.25),
    ok("double_exponent", "ratio", "1e-1", 0.1),
    ok("double_negative_infinity", "anything", "-.inf", -std::numeric_limits<double>::infinity()),
    fails("double_above_max", "ratio", "1.5", kRange, "must be in [0, 1], got 1.5"),
    fails("double_nan_out_of_range", "ratio", ".nan", kRange, "must be in [0, 1], got .nan"),
    fails("double_from_text", "ratio", "half", kWrong, "expected double, got half"),
    fails("double_from_bool", "ratio", "true", kWrong, "expected double, got true"),
    ok("string", "text", "hello world", std::string("hello world")),
    ok("string_from_number_literal", "text", "64", std::string("64")),
    ok("string_quoted", "text", "'a: b'", std::string("a: b")),
    fails("string_from_map", "text", "{a: 1}", kWrong, "expected text, got a mapping"),
    fails("string_from_list", "text", "[a]", kWrong, "expected text, got a list"),
    ok("enum", "mode", "slow", std::string("slow")),
    fails("enum_typo", "mode", "slwo", kRange, "must be one of fast, slow, exact, got 'slwo'; did you mean slow?"),
    fails("enum_far_off", "mode", "turbo", kRange, "must be one of fast, slow, exact, got 'turbo'"),
    ok("path_relative_glob", "input", "images/*.png", std::string("/data/pipelines/images/*.png")),
    ok("path_absolute", "input", "/abs/x.png", std::string("/abs/x.png")),
    ok("path_parent", "input", "../calib/a.yml", std::string("/data/calib/a.yml")),
    ok("path_tilde_not_expanded", "input", "~/x.png", std::string("/data/pipelines/~/x.png")),
    ok("path_empty_stays_empty", "input", "''", std::string("")),
    fails("path_from_list", "input", "[a.png]", kWrong, "expected a path, got a list"),
    ok("output_path_relative", "output", "results/run1", std::string("/out/results/run1")),
    ok("output_path_absolute", "output", "/var/r.json", std::string("/var/r.json")),
    ok("int_list", "sizes", "[1, 2, 3]", Ints{1, 2, 3}),
    ok("int_list_empty", "sizes", "[]", Ints{}),
    fails("int_list_element_type", "sizes", "[1, 2.5]", kWrong, "element 2: expected int, got 2.5"),
    fails("int_list_element_range", "sizes", "[1, 200]", kRange, "element 2: must be in [1, 100], got 200"),
    fails("int_list_from_scalar", "sizes", "5", kWrong, "expected a list of int, got 5"),
    fails("int_list_from_map", "sizes", "{a: 1}", kWrong, "expected a list of int, got a mapping"),
    ok("double_list", "weights", "[0, 0.5]", Doubles{0.0, 0.5}),
    fails("double_list_element_range", "weights", "[0.5, 2]", kRange, "element 2: must be in [0, 1], got 2"),
    ok("string_list", "names", "[a, 1, true]", Strings{"a", "1", "true"}),
    fails("string_list_nested", "names", "[a, [b]]", kWrong, "element 2: expected text, got a list"),
    ok("path_list", "files", "[a.png, /b.png, 'sub/*.jpg']",
       Strings{"/data/pipelines/a.png", "/b.png", "/data/pipelines/sub/*.jpg"}),
    fails("path_list_from_scalar", "files", "a.png", kWrong, "expected a list of paths, got a.png"),
    fails("path_list_nested", "files", "[a.png, {b: 1}]", kWrong, "element 2: expected a path, got a mapping"),
};

void PrintTo(const DecodeCase& c, std::ostream* os) { *os << c.name << " (" << c.param << ": " << c.yaml << ")"; }

class DecodeParamTest : public ::testing::TestWithParam<DecodeCase> {};

TEST_P(DecodeParamTest, Decodes) {
  const auto& c = GetParam();
  std::string kind, message;
  const auto value = core::decode_param(spec_of(c.param), YAML::Load(c.yaml), kBaseDir, kOutputDir, kind, message);
  if (c.value) {
    ASSERT_TRUE(value.has_value()) << kind << ": " << message;
    EXPECT_EQ(value->index(), c.value->index()) << format_value(*value);
    EXPECT_EQ(*value, *c.value) << format_value(*value) << " vs " << format_value(*c.value);
  } else {
    ASSERT_FALSE(value.has_value()) << "decoded to " << format_value(*value);
    EXPECT_EQ(kind, c.kind);
    EXPECT_EQ(message, c.message);
  }
}

INSTANTIATE_TEST_SUITE_P(Types, DecodeParamTest, ::testing::ValuesIn(kCases),
                         [](const auto& info) { return info.param.name; });

TEST(DecodeParam, NanWithoutRangeIsAccepted) {
  std::string kind, message;
  const auto value = core::decode_param(spec_of("anything"), YAML::Load(".nan"), kBaseDir, kOutputDir, kind, message);
  ASSERT_TRUE(value.has_value());
  EXPECT_TRUE(std::isnan(std::get<double>(*value)));
}

TEST(DecodeParam, DefaultPathsResolveLikeWrittenOnes) {
  EXPECT_EQ(std::get<std::string>(core::resolve_default_path(spec_of("output"), kBaseDir, kOutputDir)),
            "/out/report.json");
  EXPECT_EQ(std::get<Strings>(core::resolve_default_path(spec_of("files"), kBaseDir, kOutputDir)),
            Strings{"/data/pipelines/default.png"});
  EXPECT_EQ(std::get<std::string>(core::resolve_default_path(spec_of("input"), kBaseDir, kOutputDir)), "");
  EXPECT_EQ(std::get<I>(core::resolve_default_path(spec_of("count"), kBaseDir, kOutputDir)), 3);
}

// Decoded values fit the stage's own struct: the binder reads back what decode_param produced.
TEST(DecodeParam, DecodedValuesFeedTheBinder) {
  ParamBinder<AllTypes> binder;
  AllTypes::declare(binder);
  ParamValues values;
  std::string kind, message;
  values.set("ratio", *core::decode_param(spec_of("ratio"), YAML::Load("1"), kBaseDir, kOutputDir, kind, message));
  values.set("sizes", *core::decode_param(spec_of("sizes"), YAML::Load("[4, 5]"), kBaseDir, kOutputDir, kind, message));
  const AllTypes decoded = binder.decode(values);
  EXPECT_DOUBLE_EQ(decoded.ratio, 1.0);
  EXPECT_EQ(decoded.sizes, (std::vector<int>{4, 5}));
}

}  // namespace
}  // namespace visionpipe::test

// Pipeline variables: `${name}` filled in from --var, the environment, a file's `vars:` default or
// (for `data`) the built-in folder, in that order; every mistake named at its file:line:column
// with its node and key; the value then validated like any other.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path data_dir() { return fs::path(VISIONPIPE_SOURCE_DIR) / "tests" / "core" / "pipeline" / "data" / "variables"; }

std::string messages(const std::vector<core::Diagnostic>& diagnostics) { return core::format_diagnostics(diagnostics); }

// An environment variable set for one test, and put back as it was.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, std::optional<std::string> value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value) ::setenv(name, value->c_str(), 1);
    else ::unsetenv(name);
  }
  ~ScopedEnv() {
    if (old_) ::setenv(name_, old_->c_str(), 1);
    else ::unsetenv(name_);
  }
  ScopedEnv(const ScopedEnv&) = delete;
  ScopedEnv& operator=(const ScopedEnv&) = delete;

 private:
  const char* name_;
  std::optional<std::string> old_;
};

const core::ParamSetting& param(const core::ParseResult& parsed, const std::string& node, const std::string& key) {
  for (const auto& n : parsed.doc.nodes)
    if (n.id == node) return n.params.at(key);
  throw std::runtime_error("no node " + node);
}

const core::VariableValue* variable(const core::ParseResult& parsed, const std::string& name) {
  for (const auto& v : parsed.variables)
    if (v.name == name) return &v;
  return nullptr;
}

const core::Diagnostic* first_of_kind(const std::vector<core::Diagnostic>& diagnostics, const std::string& kind) {
  for (const auto& d : diagnostics)
    if (d.kind == kind) return &d;
  return nullptr;
}

class VariablesTest : public ::testing::Test {
 protected:
  VariablesTest() { registry_.load_file(fs::path(VISIONPIPE_TEST_PLUGIN_DIR) / "visionpipe-test.so"); }
  core::ValidationResult validate(const core::ParseResult& parsed) {
    core::ValidateOptions options;
    options.check_input_files = false;
    return core::validate_pipeline(parsed, registry_, options);
  }
  core::Registry registry_;
};

// The default fills in the value, which is then typed by what it says: "${count}" is quoted only
// because YAML's flow syntax needs it, and the counter's int parameter takes the 2.
TEST_F(VariablesTest, AFileDefaultIsFilledInAndTypedByItsValue) {
  ScopedEnv no_start("VISIONPIPE_START", std::nullopt), no_count("VISIONPIPE_COUNT", std::nullopt);
  const auto parsed = core::load_pipeline(data_dir() / "base.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << messages(parsed.diagnostics);
  EXPECT_EQ(param(parsed, "x", "start").value.as<int>(), 5);
  EXPECT_EQ(param(parsed, "x", "count").value.as<int>(), 2);
  const auto result = validate(parsed);
  EXPECT_TRUE(result.ok()) << messages(result.diagnostics);
  ASSERT_NE(variable(parsed, "start"), nullptr);
  EXPECT_EQ(variable(parsed, "start")->value, "5");
  EXPECT_THAT(variable(parsed, "start")->origin, HasSubstr("base.yaml:4"));
  ASSERT_EQ(result.variables.size(), 2u);  // the result carries them, for validate's output
}

TEST_F(VariablesTest, CommandLineThenEnvironmentThenTheOutermostFilesDefault) {
  ScopedEnv no_count("VISIONPIPE_COUNT", std::nullopt);
  {
    ScopedEnv no_start("VISIONPIPE_START", std::nullopt);
    const auto derived = core::load_pipeline(data_dir() / "derived.yaml");
    ASSERT_TRUE(derived.diagnostics.empty()) << messages(derived.diagnostics);
    EXPECT_EQ(param(derived, "x", "start").value.as<int>(), 7);  // derived.yaml's default, not base.yaml's 5
    EXPECT_THAT(variable(derived, "start")->origin, HasSubstr("derived.yaml"));
  }
  ScopedEnv start("VISIONPIPE_START", "11");
  const auto from_env = core::load_pipeline(data_dir() / "derived.yaml");
  EXPECT_EQ(param(from_env, "x", "start").value.as<int>(), 11);
  EXPECT_EQ(variable(from_env, "start")->origin, "VISIONPIPE_START");
  const auto from_command_line = core::load_pipeline(data_dir() / "derived.yaml", {}, {{"start", "13"}});
  EXPECT_EQ(param(from_command_line, "x", "start").value.as<int>(), 13);
  EXPECT_EQ(variable(from_command_line, "start")->origin, "--var start");
}

// The environment is read for declared names and `data` only: VISIONPIPE_PLUGIN_PATH and the like
// are never taken for an undeclared ${plugin_path}.
TEST_F(VariablesTest, AnUnknownNameIsAnErrorAtItsValueWithNodeAndKey) {
  ScopedEnv env("VISIONPIPE_SPEED", "3");
  const auto parsed = core::load_pipeline_string(
      "nodes:\n"
      "  - id: x\n"
      "    stage: test.counter\n"
      "    params: {count: 2, start: \"${speed}\"}\n",
      data_dir() / "inline.yaml");
  const core::Diagnostic* d = first_of_kind(parsed.diagnostics, core::kind::kVariable);
  ASSERT_NE(d, nullptr) << messages(parsed.diagnostics);
  EXPECT_EQ(d->loc.line, 4);
  EXPECT_EQ(d->loc.column, 31);
  EXPECT_EQ(d->node_id, "x");
  EXPECT_EQ(d->key, "start");
  EXPECT_THAT(d->message, HasSubstr("unknown variable 'speed'"));
  EXPECT_THAT(d->message, HasSubstr("--var speed=VALUE"));
  EXPECT_FALSE(validate(parsed).ok());
}

TEST_F(VariablesTest, MistakesOfFormAreErrors) {
  const std::string head = "nodes:\n  - id: x\n    stage: test.counter\n";
  struct Case {
    std::string yaml, message;
  };
  const Case cases[] = {
      {"vars: [a, b]\n" + head, "'vars' must be a mapping"},
      {"vars: {2fast: 1}\n" + head, "a variable name is letters, digits and '_'"},
      {"vars: {a: [1, 2]}\n" + head, "its default must be one value"},
      {"vars: {a: null}\n" + head + "    params: {start: \"${a}\"}\n", "has no default: give --var a=VALUE or set VISIONPIPE_A"},
      {head + "    params: {start: \"${start\"}\n", "'${' is not closed by '}'"},
      {head + "    params: {start: \"${1x}\"}\n", "'${1x}' is not a variable name"},
  };
  for (const Case& c : cases) {
    const auto parsed = core::load_pipeline_string(c.yaml, data_dir() / "inline.yaml");
    const core::Diagnostic* d = first_of_kind(parsed.diagnostics, core::kind::kVariable);
    ASSERT_NE(d, nullptr) << c.yaml;
    EXPECT_THAT(d->message, HasSubstr(c.message)) << c.yaml;
    EXPECT_GT(d->loc.line, 0) << c.yaml;
  }
}

TEST_F(VariablesTest, ADoubledDollarIsALiteralAndSubgraphsSeeThePipelinesVariables) {
  const auto literal = core::load_pipeline_string(
      "nodes:\n  - id: x\n    stage: test.counter\n    params: {label: \"cost $${x} and ${y}\"}\nvars: {y: 4}\n",
      data_dir() / "inline.yaml");
  ASSERT_TRUE(literal.diagnostics.empty()) << messages(literal.diagnostics);
  EXPECT_EQ(param(literal, "x", "label").value.Scalar(), "cost ${x} and 4");

  ScopedEnv no_factor("VISIONPIPE_FACTOR", std::nullopt);
  const auto parsed = core::load_pipeline(data_dir() / "uses_subgraph.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << messages(parsed.diagnostics);
  EXPECT_EQ(param(parsed, "pair/scale", "factor").value.as<double>(), 3);
  const auto result = validate(parsed);
  EXPECT_TRUE(result.ok()) << messages(result.diagnostics);
}

TEST_F(VariablesTest, SetValuesAreFilledInAndTheirMistakesPlacedOnTheCommandLine) {
  ScopedEnv no_start("VISIONPIPE_START", std::nullopt), no_count("VISIONPIPE_COUNT", std::nullopt);
  const auto parsed = core::load_pipeline(data_dir() / "base.yaml", {"x.step=${count}"});
  ASSERT_TRUE(parsed.diagnostics.empty()) << messages(parsed.diagnostics);
  EXPECT_EQ(param(parsed, "x", "step").value.as<int>(), 2);

  const auto wrong = core::load_pipeline(data_dir() / "base.yaml", {"x.count=5", "x.step=${nope}"});
  const core::Diagnostic* d = first_of_kind(wrong.diagnostics, core::kind::kVariable);
  ASSERT_NE(d, nullptr) << messages(wrong.diagnostics);
  EXPECT_EQ(d->loc.file, "<command line>");
  EXPECT_EQ(d->loc.line, 2);  // the second --set
  EXPECT_EQ(d->loc.column, 8);
  EXPECT_EQ(d->node_id, "x");
  EXPECT_EQ(d->key, "step");
}

// `data` is a folder: relative, it is taken against the current directory (command line,
// environment) or the declaring file's folder (a default); unset, the per-user data folder.
TEST_F(VariablesTest, DataIsAFolderFoundWhereverItWasGiven) {
  const std::string yaml = "nodes:\n  - {id: x, stage: test.counter, params: {label: \"${data}/set\"}}\n";
  const fs::path cwd = fs::current_path();
  {
    ScopedEnv env("VISIONPIPE_DATA", "relative/folder");
    const auto parsed = core::load_pipeline_string(yaml, data_dir() / "inline.yaml");
    EXPECT_EQ(param(parsed, "x", "label").value.Scalar(), (cwd / "relative/folder/set").string());
    EXPECT_EQ(variable(parsed, "data")->origin, "VISIONPIPE_DATA");
    const auto given = core::load_pipeline_string(yaml, data_dir() / "inline.yaml", {}, {{"data", "/srv/d"}});
    EXPECT_EQ(param(given, "x", "label").value.Scalar(), "/srv/d/set");
  }
  ScopedEnv no_data("VISIONPIPE_DATA", std::nullopt), xdg("XDG_DATA_HOME", "/tmp/xdg-test");
  const auto builtin = core::load_pipeline_string(yaml, data_dir() / "inline.yaml");
  EXPECT_EQ(param(builtin, "x", "label").value.Scalar(), "/tmp/xdg-test/visionpipe/data/set");
  EXPECT_THAT(variable(builtin, "data")->origin, HasSubstr("built-in default"));
  const auto declared = core::load_pipeline_string("vars: {data: ../sets}\n" + yaml, data_dir() / "inline.yaml");
  EXPECT_EQ(param(declared, "x", "label").value.Scalar(), (data_dir().parent_path() / "sets/set").string());
}

TEST_F(VariablesTest, AVarNothingUsesIsAWarningExceptData) {
  ScopedEnv no_start("VISIONPIPE_START", std::nullopt), no_count("VISIONPIPE_COUNT", std::nullopt);
  const auto parsed = core::load_pipeline(data_dir() / "base.yaml", {}, {{"strat", "1"}, {"data", "/x"}});
  ASSERT_EQ(parsed.diagnostics.size(), 1u) << messages(parsed.diagnostics);
  EXPECT_EQ(parsed.diagnostics[0].severity, core::Severity::kWarning);
  EXPECT_EQ(parsed.diagnostics[0].key, "strat");
  EXPECT_TRUE(validate(parsed).ok());
}

}  // namespace
}  // namespace visionpipe::test

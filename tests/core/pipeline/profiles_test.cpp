// Runtime profiles at load and validate time: the `profiles:` block is parsed and merged, and every
// profile's settings, not only the default's, are checked against the stages' contracts, each
// mistake named at its file:line:column (over the test plugin's stages, tests/support).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"
#include "host_stage.hpp"
#include "test_number.hpp"

namespace visionpipe::test {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

fs::path data_dir() { return fs::path(VISIONPIPE_SOURCE_DIR) / "tests" / "core" / "pipeline" / "data"; }

// Lines 1-15; a test's `underwater` settings start at line 16, column 5.
const std::string kHead =
    "nodes:\n"
    "  - id: numbers\n"
    "    stage: test.counter\n"
    "    params: {count: 3}\n"
    "  - id: pressure\n"
    "    stage: test.readings\n"
    "    params: {values: [1, 2, 3]}\n"
    "  - id: scale\n"
    "    stage: test.scale\n"
    "    inputs: {in: numbers.value}\n"
    "profiles:\n"
    "  default: land\n"
    "  select: {from: pressure.value, threshold: 1.5, hysteresis: 0.2, above: underwater, below: land}\n"
    "  land: {}\n"
    "  underwater:\n";

class ProfilesValidateTest : public ::testing::Test {
 protected:
  ProfilesValidateTest() { registry_.load_file(fs::path(VISIONPIPE_TEST_PLUGIN_DIR) / "visionpipe-test.so"); }

  core::ValidationResult validate(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
    core::ValidateOptions options;
    options.check_input_files = false;
    return core::validate_pipeline(core::load_pipeline_string(yaml, data_dir() / "profiles.yaml", overrides), registry_,
                                   options);
  }

  // The only error of validating kHead + `underwater`, which must be of `kind`.
  core::Diagnostic only_error(const std::string& underwater, const std::string& kind) {
    const auto result = validate(kHead + underwater);
    std::vector<core::Diagnostic> errors;
    for (const auto& d : result.diagnostics)
      if (d.severity == core::Severity::kError) errors.push_back(d);
    EXPECT_EQ(errors.size(), 1u) << core::format_diagnostics(result.diagnostics);
    if (errors.empty()) return {};
    EXPECT_EQ(errors.front().kind, kind) << core::format_diagnostic(errors.front());
    EXPECT_EQ(errors.front().loc.file, (data_dir() / "profiles.yaml").string());
    return errors.front();
  }

  core::Registry registry_;
};

TEST_F(ProfilesValidateTest, AValidBlockResolvesEveryProfileAndTheSelector) {
  const auto result = validate(kHead + "    scale.factor: 7\n");
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  ASSERT_TRUE(result.pipeline.profiles);
  const core::ResolvedProfiles& p = *result.pipeline.profiles;
  EXPECT_EQ(p.names, (std::vector<std::string>{"land", "underwater"}));
  EXPECT_EQ(p.default_profile, 0u);
  EXPECT_EQ(p.above, 1u);
  EXPECT_EQ(p.below, 0u);
  EXPECT_DOUBLE_EQ(p.threshold, 1.5);
  EXPECT_DOUBLE_EQ(p.hysteresis, 0.2);
  ASSERT_EQ(p.nodes.size(), 1u);
  EXPECT_EQ(result.pipeline.nodes[p.nodes[0]].id, "scale");
  ASSERT_TRUE(p.selector_node);
  EXPECT_EQ(result.pipeline.nodes[*p.selector_node].id, "pressure");
  EXPECT_LT(*p.selector_node, p.nodes[0]) << "the selector's node is ordered before the nodes it reconfigures";
  // land keeps the node's own value (the default 2), underwater has its setting.
  EXPECT_EQ(std::get<double>(p.values[0][0].at("factor")), 2.0);
  EXPECT_EQ(std::get<double>(p.values[1][0].at("factor")), 7.0);
  EXPECT_EQ(std::get<bool>(p.values[1][0].at("accumulate")), false);
  EXPECT_EQ(std::get<double>(result.pipeline.nodes[p.nodes[0]].params.at("factor")), 2.0);
  // --set profiles.default: the nodes start with that profile's values.
  const auto underwater = validate(kHead + "    scale.factor: 7\n", {"profiles.default=underwater"});
  ASSERT_TRUE(underwater.ok()) << core::format_diagnostics(underwater.diagnostics);
  EXPECT_EQ(underwater.pipeline.profiles->default_profile, 1u);
  EXPECT_EQ(std::get<double>(underwater.pipeline.nodes[underwater.pipeline.profiles->nodes[0]].params.at("factor")), 7.0);
}

TEST_F(ProfilesValidateTest, ASettingOfAnUnknownNodeIsNamedAtItsKeyWithTheNearestId) {
  const auto d = only_error("    scal.factor: 7\n", "dangling_reference");
  EXPECT_EQ(d.loc.line, 16);
  EXPECT_EQ(d.loc.column, 5);
  EXPECT_THAT(d.message, HasSubstr("profile 'underwater': 'scal.factor' names node 'scal'"));
  EXPECT_THAT(d.message, HasSubstr("did you mean scale?"));
}

TEST_F(ProfilesValidateTest, AnUnknownParameterIsNamedWithTheNearestName) {
  const auto d = only_error("    scale.factr: 7\n", "unknown_key");
  EXPECT_EQ(d.loc.line, 16);
  EXPECT_EQ(d.loc.column, 5);
  EXPECT_THAT(d.message, HasSubstr("stage test.scale (node 'scale') has no parameter 'factr' (reconfigurable: factor)"));
  EXPECT_THAT(d.message, HasSubstr("did you mean factor?"));
}

TEST_F(ProfilesValidateTest, ANonReconfigurableParameterIsRefused) {
  const auto d = only_error("    scale.factor: 3\n    scale.accumulate: true\n", "profile");
  EXPECT_EQ(d.loc.line, 17);
  EXPECT_EQ(d.loc.column, 5);
  EXPECT_THAT(d.message, HasSubstr("parameter 'accumulate' of stage test.scale is not reconfigurable"));
  EXPECT_THAT(d.message, HasSubstr("(reconfigurable: factor)"));
}

TEST_F(ProfilesValidateTest, BadValuesOfANonDefaultProfileAreCheckedLikeTheNodesOwn) {
  const auto wrong = only_error("    scale.factor: abc\n", "wrong_type");
  EXPECT_EQ(wrong.loc.line, 16);
  EXPECT_EQ(wrong.loc.column, 19);  // the value
  EXPECT_THAT(wrong.message, HasSubstr("profile 'underwater': expected double"));
  const auto range = only_error("    scale.factor: 1e9\n", "out_of_range");
  EXPECT_EQ(range.loc.line, 16);
  EXPECT_THAT(range.message, HasSubstr("profile 'underwater'"));
  // The default profile is checked the same way.
  std::string land_bad = kHead + "    scale.factor: 3\n";
  land_bad.replace(land_bad.find("  land: {}"), 10, "  land: {scale.factor: [1]}");
  const auto result = validate(land_bad);
  EXPECT_FALSE(result.ok());
  EXPECT_THAT(core::format_diagnostics(result.diagnostics), HasSubstr(":14:"));
  EXPECT_THAT(core::format_diagnostics(result.diagnostics), HasSubstr("profile 'land'"));
}

TEST_F(ProfilesValidateTest, ProfileNamesInDefaultAndSelectMustBeDeclared) {
  std::string yaml = kHead + "    scale.factor: 3\n";
  yaml.replace(yaml.find("default: land"), 13, "default: lnd");
  yaml.replace(yaml.find("above: underwater"), 17, "above: undrwater");
  const auto result = validate(yaml);
  const std::string text = core::format_diagnostics(result.diagnostics);
  EXPECT_THAT(text, HasSubstr("profiles.yaml:12:12: error"));
  EXPECT_THAT(text, HasSubstr("default names profile 'lnd', which is not declared (profiles: land, underwater); did "
                              "you mean land?"));
  EXPECT_THAT(text, HasSubstr("above names profile 'undrwater'"));
  EXPECT_THAT(text, HasSubstr("did you mean underwater?"));
}

TEST_F(ProfilesValidateTest, TheSelectorReadsAScalarOutputOfAnExistingNode) {
  std::string yaml = kHead + "    scale.factor: 3\n";
  yaml.replace(yaml.find("from: pressure.value"), 20, "from: numbers.value");
  const auto typed = validate(yaml);
  EXPECT_THAT(core::format_diagnostics(typed.diagnostics),
              HasSubstr("profiles.yaml:13:18: error: key 'from': select: the selector compares a reading with its "
                        "threshold: it needs a 'scalar' output, but numbers.value produces 'test.number'"));
  yaml.replace(yaml.find("from: numbers.value"), 19, "from: presure.value");
  EXPECT_THAT(core::format_diagnostics(validate(yaml).diagnostics), HasSubstr("did you mean pressure?"));
  std::string no_threshold = kHead + "    scale.factor: 3\n";
  no_threshold.replace(no_threshold.find("threshold: 1.5, "), 16, "");
  EXPECT_THAT(core::format_diagnostics(validate(no_threshold).diagnostics), HasSubstr("select: 'threshold' is missing"));
}

// A gauge reading what a reconfigured node made could only decide a frame after waiting for it.
TEST_F(ProfilesValidateTest, TheSelectorMustNotDependOnANodeTheProfilesSet) {
  struct Gauge final : Stage {
    void process(ProcessContext&) override {}
  };
  registry_.add_stage(vp_test::host_stage(
      "host.gauge",
      Contract{}.input(InputPort<visionpipe_test::TestNumber>{"in", "a number"}).output(OutputPort<Scalar>{"value", "it"}),
      [] { return std::make_unique<Gauge>(); }));
  std::string yaml = kHead + "    scale.factor: 3\n" + "";
  yaml.replace(yaml.find("profiles:\n"), 0, "  - id: gauge\n    stage: host.gauge\n    inputs: {in: scale.out}\n");
  yaml.replace(yaml.find("from: pressure.value"), 20, "from: gauge.value");
  const std::string text = core::format_diagnostics(validate(yaml).diagnostics);
  EXPECT_THAT(text, HasSubstr("profiles.yaml:16:18: error: key 'from': select: 'gauge.value' depends on node 'scale', "
                              "which the profiles reconfigure"))
      << text;
}

TEST_F(ProfilesValidateTest, SubgraphInstancesAreNamedByTheirNodesIds) {
  // two_affine.yaml: instances pair0 and pair1 of affine.yaml (nodes scale and add).
  const std::string base = "extends: subgraph/two_affine.yaml\nprofiles:\n  default: a\n  a: {}\n  b:\n";
  const auto good = validate(base + "    pair0/scale.factor: 5\n    pair1/scale.factor: 6\n");
  ASSERT_TRUE(good.ok()) << core::format_diagnostics(good.diagnostics);
  EXPECT_EQ(good.pipeline.profiles->nodes.size(), 2u);
  const auto bad = validate(base + "    pair0.factor: 5\n");
  EXPECT_THAT(core::format_diagnostics(bad.diagnostics),
              HasSubstr("profiles.yaml:6:5: error: node 'pair0', key 'factor': profile 'b': 'pair0.factor' names node "
                        "'pair0', which the pipeline does not have ('pair0' is a subgraph instance: name one of its "
                        "nodes, e.g. pair0/scale.factor)"));
}

TEST_F(ProfilesValidateTest, ADerivedFileMergesProfilesSettingBySetting) {
  const auto result = validate("extends: profiles_base.yaml\nprofiles:\n  underwater: {scale.factor: 9}\n");
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  const core::ResolvedProfiles& p = *result.pipeline.profiles;
  EXPECT_EQ(p.names, (std::vector<std::string>{"land", "underwater"}));
  EXPECT_EQ(std::get<double>(p.values[1][0].at("factor")), 9.0);
  ASSERT_TRUE(p.selector_node);
}

TEST_F(ProfilesValidateTest, StructuralMistakesAreNamed) {
  const auto dots = validate(kHead + "    factor: 3\n");
  EXPECT_THAT(core::format_diagnostics(dots.diagnostics),
              HasSubstr("profiles.yaml:16:5: error: key 'factor': profile 'underwater': a setting is written node.param"));
  const auto set = validate(kHead + "    scale.factor: 3\n", {"profiles.land=x"});
  EXPECT_THAT(core::format_diagnostics(set.diagnostics), HasSubstr("profiles.default=NAME"));
  std::string unknown = kHead + "    scale.factor: 3\n";
  unknown.replace(unknown.find("hysteresis: 0.2"), 15, "hysterisis: 0.2");
  EXPECT_THAT(core::format_diagnostics(validate(unknown).diagnostics), HasSubstr("did you mean hysteresis?"));
}

}  // namespace
}  // namespace visionpipe::test

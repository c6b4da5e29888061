// Renames that keep the old name for one release: a stage's kDeprecatedNames and a parameter's
// deprecated_alias. A pipeline written with an old name validates and runs with a `deprecated`
// warning at the old name's file:line:col; both names at once is an error; an old name that
// collides with a real one is refused when the stage registers.
#include <gtest/gtest.h>

#include <array>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>
#include <visionpipe/plugin.hpp>

#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"

namespace {

namespace core = visionpipe::core;
using visionpipe::Contract;
using visionpipe::OutputPort;
using visionpipe::ParamBinder;
using visionpipe::ParamIssue;

// What the stage was built with, for the test to read.
struct Seen {
  std::string directory;
  int every = 0;
};

// A source renamed from "old.writer" to "test.writer", whose `directory` was `folder` and whose
// `every` was `each` (required, so a missing value would show).
class Writer final : public visionpipe::Stage {
 public:
  static constexpr std::string_view kName = "test.writer";
  static constexpr std::array<std::string_view, 1> kDeprecatedNames{"old.writer"};
  static constexpr std::string_view kSummary = "a renamed stage with renamed parameters";
  static constexpr OutputPort<visionpipe::Image> kOut{"out", "nothing"};
  struct Params {
    std::string directory = "out";
    int every = 1;
    static void declare(ParamBinder<Params>& b) {
      b.field("directory", &Params::directory, "folder").deprecated_alias("folder");
      b.field("every", &Params::every, "write every n-th frame").min(1).required().deprecated_alias("each");
      b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
        if (p.every == 13) issues.push_back({"every", "13 is refused"});
      });
    }
  };
  static Contract contract() { return Contract().output(kOut); }
  explicit Writer(const Params& p) {
    if (seen) *seen = {p.directory, p.every};
  }
  void process(visionpipe::ProcessContext&) override {}
  static inline Seen* seen = nullptr;
};

// Collects what Registrar::add<S>() produces, then registers it in a Registry as the host.
class Collect final : public visionpipe::Registrar {
 public:
  void add_stage(visionpipe::StageInfo info) override { stages.push_back(std::move(info)); }
  void add_packet_type(visionpipe::PacketTypeInfo) override {}
  std::vector<visionpipe::StageInfo> stages;
};

visionpipe::StageInfo writer_info() {
  Collect c;
  c.add<Writer>();
  return std::move(c.stages.at(0));
}

visionpipe::StageInfo plain_stage(std::string name, std::vector<std::string> deprecated_names = {}) {
  visionpipe::StageInfo info = writer_info();
  info.name = std::move(name);
  info.deprecated_names = std::move(deprecated_names);
  return info;
}

// One diagnostic as "severity kind place node key: message", so that a test states it in one line.
std::string summary(const core::Diagnostic& d) {
  return std::string(d.severity == core::Severity::kError ? "error " : "warning ") + d.kind + " " + d.loc.str() +
         " " + d.node_id + " " + d.key + ": " + d.message;
}

std::vector<std::string> summaries(const core::ValidationResult& result) {
  std::vector<std::string> out;
  for (const auto& d : result.diagnostics) out.push_back(summary(d));
  return out;
}

const std::string kGoes = " (the old name goes in the next release)";
// Lines 1-3 of every pipeline below: one node of test.writer; params start at line 4.
const std::string kWriterNode = "nodes:\n  - id: w\n    stage: test.writer\n";

class Deprecation : public ::testing::Test {
 protected:
  Deprecation() {
    registry_.add_stage(writer_info());
    Writer::seen = &seen_;
  }
  ~Deprecation() override { Writer::seen = nullptr; }
  core::ValidationResult validate(const std::string& yaml, const std::vector<std::string>& overrides = {}) {
    return core::validate_pipeline(core::load_pipeline_string(yaml, "p.yaml", overrides), registry_);
  }
  void build(const core::ValidationResult& result) {
    ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
    const auto& node = result.pipeline.nodes.at(0);
    ASSERT_TRUE(registry_.create_stage(*node.stage, node.params));
  }
  core::Registry registry_;
  Seen seen_;
};

TEST_F(Deprecation, AddReadsTheStagesDeprecatedNamesAndTheParametersAliases) {
  const visionpipe::StageInfo info = writer_info();
  EXPECT_EQ(info.deprecated_names, std::vector<std::string>{"old.writer"});
  ASSERT_EQ(info.contract.params.size(), 2u);
  EXPECT_EQ(info.contract.params[0].deprecated_aliases, std::vector<std::string>{"folder"});
  EXPECT_EQ(info.contract.params[1].deprecated_aliases, std::vector<std::string>{"each"});
}

TEST_F(Deprecation, TheRegistryFindsAStageByItsOldNameButListsOnlyTheNewOne) {
  EXPECT_TRUE(registry_.errors().empty());
  const core::StageEntry* entry = registry_.find_stage("old.writer");
  ASSERT_NE(entry, nullptr);
  EXPECT_EQ(entry, registry_.find_stage("test.writer"));
  EXPECT_EQ(entry->info.name, "test.writer");
  EXPECT_EQ(registry_.stage_names(), std::vector<std::string>{"test.writer"});
}

TEST_F(Deprecation, AnOldStageNameValidatesAndRunsWithAWarningAtItsPlace) {
  const auto result = validate("nodes:\n  - id: w\n    stage: old.writer\n    params: {every: 2}\n");
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(summaries(result), std::vector<std::string>{"warning deprecated p.yaml:3:12 w stage: stage 'old.writer' "
                                                        "is deprecated: use 'test.writer'" + kGoes});
  EXPECT_EQ(core::format_diagnostic(result.diagnostics.at(0)),
            "p.yaml:3:12: warning: node 'w', key 'stage': stage 'old.writer' is deprecated: use 'test.writer'" + kGoes +
                " [deprecated]");
  EXPECT_EQ(result.pipeline.nodes.at(0).stage->info.name, "test.writer");
  build(result);
  EXPECT_EQ(seen_.every, 2);
}

TEST_F(Deprecation, AnOldParameterNameReachesTheNewFieldWithAWarningAtItsKey) {
  const auto result = validate(kWriterNode + "    params:\n      folder: frames\n      each: 3\n");
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(summaries(result),
            (std::vector<std::string>{
                "warning deprecated p.yaml:6:7 w each: parameter 'each' is deprecated: use 'every'" + kGoes,
                "warning deprecated p.yaml:5:7 w folder: parameter 'folder' is deprecated: use 'directory'" + kGoes}));
  // The required `every` counts as set, and the stage sees both values under their new names.
  EXPECT_FALSE(result.pipeline.nodes.at(0).params.all().count("folder"));
  build(result);
  EXPECT_EQ(seen_.directory, "frames");
  EXPECT_EQ(seen_.every, 3);
}

TEST_F(Deprecation, AnOldParameterNameInSetWarnsAtTheCommandLine) {
  const auto result = validate(kWriterNode, {"w.each=4"});
  EXPECT_TRUE(result.ok());
  EXPECT_EQ(summaries(result), std::vector<std::string>{"warning deprecated <command line>:1:3 w each: parameter "
                                                        "'each' is deprecated: use 'every'" + kGoes});
  build(result);
  EXPECT_EQ(seen_.every, 4);
}

TEST_F(Deprecation, BothNamesOfOneParameterAreAnErrorNamingBoth) {
  const auto result = validate(kWriterNode + "    params:\n      every: 2\n      each: 3\n");
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(summaries(result), std::vector<std::string>{"error bad_structure p.yaml:6:7 w each: parameter 'every' is "
                                                        "given twice: as 'every' at p.yaml:5:7 and by its deprecated "
                                                        "name 'each' here; keep 'every'"});
  // The file's new name and an old name in --set: the same.
  EXPECT_FALSE(validate(kWriterNode + "    params: {every: 2}\n", {"w.each=4"}).ok());
}

TEST_F(Deprecation, ACrossCheckOnARenamedParameterPointsAtTheOldKeysValue) {
  const auto result = validate(kWriterNode + "    params: {each: 13}\n");
  EXPECT_FALSE(result.ok());
  ASSERT_EQ(result.diagnostics.size(), 2u) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(summary(result.diagnostics[1]), "error out_of_range p.yaml:4:20 w every: 13 is refused");
}

TEST_F(Deprecation, JsonListsTheWarningWithItsKind) {
  const auto result = validate("nodes:\n  - id: w\n    stage: old.writer\n    params: {every: 1}\n");
  const nlohmann::json j = core::diagnostics_to_json(result.diagnostics);
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["kind"], "deprecated");
  EXPECT_EQ(j[0]["severity"], "warning");
  EXPECT_EQ(j[0]["line"], 3);
  EXPECT_EQ(j[0]["column"], 12);
}

// Each case registers one more stage beside test.writer (old name old.writer) and is refused.
TEST(DeprecatedNameCollisions, AreRefusedWhenTheStageRegisters) {
  struct Case {
    const char* name;
    visionpipe::StageInfo info;
    const char* expected;
  };
  visionpipe::StageInfo param_clash = plain_stage("test.params");
  param_clash.contract.params[1].deprecated_aliases = {"directory"};
  visionpipe::StageInfo two_params_one_alias = plain_stage("test.params2");
  two_params_one_alias.contract.params[1].deprecated_aliases = {"folder"};
  Case cases[] = {
      {"alias is a real stage", plain_stage("test.other", {"test.writer"}),
       "stage 'test.other' declares the deprecated name 'test.writer', which is the name of a stage registered by"},
      {"alias is another stage's alias", plain_stage("test.other", {"old.writer"}),
       "which is already a deprecated name of stage 'test.writer'"},
      {"name is another stage's alias", plain_stage("old.writer"),
       "stage 'old.writer' is already a deprecated name of stage 'test.writer'"},
      {"alias is its own name", plain_stage("test.self", {"test.self"}), "which is its own name"},
      {"parameter alias is a parameter", param_clash,
       "parameter 'every' declares the deprecated name 'directory', which is the name of a parameter"},
      {"parameter alias twice", two_params_one_alias,
       "parameter 'every' declares the deprecated name 'folder', which is a deprecated name of 'directory' too"},
  };
  for (auto& c : cases) {
    SCOPED_TRACE(c.name);
    core::Registry registry;
    registry.add_stage(writer_info());
    const std::string refused_name = c.info.name;
    registry.add_stage(std::move(c.info), "test-host");
    ASSERT_EQ(registry.errors().size(), 1u);
    EXPECT_NE(registry.errors()[0].message.find(c.expected), std::string::npos) << registry.errors()[0].message;
    EXPECT_NE(registry.errors()[0].message.find("the stage is refused"), std::string::npos);
    EXPECT_EQ(registry.stage_names(), std::vector<std::string>{"test.writer"}) << "nothing of it registered";
    EXPECT_EQ(registry.find_stage("old.writer")->info.name, "test.writer");
  }
}

}  // namespace

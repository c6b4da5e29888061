// The YAML document itself: one document per file, merge keys, aliases, nesting depth, what an
// `extends` may name, and how many diagnostics a report lists.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include <nlohmann/json.hpp>

#include "pipeline_test_util.hpp"

namespace visionpipe::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

const std::string kInline = (data_dir() / "inline.yaml").lexically_normal().string();

core::ParseResult parse(const std::string& yaml) { return core::load_pipeline_string(yaml, data_dir() / "inline.yaml"); }

TEST(YamlDocument, ASecondDocumentIsAnErrorAtItsSeparator) {
  const std::string first = "nodes:\n  - {id: left, stage: test.camera}\n";
  for (const std::string& second : {std::string("---\nnodes: [\n"),  // not even valid YAML
                                    std::string("---\nname: other\n"), std::string("---\n")}) {
    const auto parsed = parse(first + second);
    ASSERT_EQ(count_errors(parsed.diagnostics), 1u) << second << core::format_diagnostics(parsed.diagnostics);
    const auto& d = parsed.diagnostics[0];
    EXPECT_EQ(d.kind, core::kind::kBadStructure);
    EXPECT_EQ(d.loc.line, 3) << second;
    EXPECT_THAT(d.message, HasSubstr("second YAML document"));
  }
  // A leading `---` and a closing `...` are one document.
  EXPECT_TRUE(parse("---\n" + first + "...\n# end\n").diagnostics.empty());
}

TEST(YamlDocument, MergeKeysAreRefusedAtTheirLine) {
  const auto parsed = parse(
      "nodes:\n"
      "  - &cam {id: left, stage: test.camera, params: {fps: 30}}\n"
      "  - <<: *cam\n"
      "    id: right\n");
  const auto* d = find_diagnostic(parsed.diagnostics, core::kind::kBadStructure);
  ASSERT_NE(d, nullptr) << core::format_diagnostics(parsed.diagnostics);
  EXPECT_EQ(d->loc.line, 3);
  EXPECT_EQ(d->loc.column, 5);
  EXPECT_THAT(d->message, HasSubstr("merge keys"));
  EXPECT_THAT(core::format_diagnostics(parsed.diagnostics), Not(HasSubstr("no parameter '<<'")));
}

TEST(YamlDocument, ADuplicateIdThroughAnAliasNamesTheAliasAndTheAnchor) {
  const auto parsed = parse(
      "nodes:\n"
      "  - &cam {id: left, stage: test.camera}\n"
      "  - {id: right, stage: test.camera}\n"
      "  - *cam\n");
  const auto* d = find_diagnostic(parsed.diagnostics, core::kind::kDuplicateId);
  ASSERT_NE(d, nullptr) << core::format_diagnostics(parsed.diagnostics);
  EXPECT_EQ(d->loc.line, 4);
  EXPECT_THAT(d->message, HasSubstr(kInline + ":2:"));
  EXPECT_THAT(d->message, HasSubstr(kInline + ":4:5"));
}

TEST(YamlDocument, DeepNestingGetsTheLimitWithItsLine) {
  for (const size_t depth : {size_t{3000}, size_t{100000}}) {
    const std::string flow = "nodes:\n  - id: a\n    stage: test.camera\n    params: {fps: " +
                             std::string(depth, '[') + std::string(depth, ']') + "}\n";
    std::string block = "nodes:\n  - id: a\n    stage: test.camera\n    params:\n      fps:\n        ";
    for (size_t i = 0; i < depth; ++i) block += "- ";
    block += "1\n";
    for (const auto& [yaml, line] : {std::pair{flow, 4}, std::pair{block, 6}}) {
      const auto parsed = parse(yaml);
      ASSERT_EQ(parsed.diagnostics.size(), 1u) << core::format_diagnostics(parsed.diagnostics).substr(0, 2000);
      const auto& d = parsed.diagnostics[0];
      EXPECT_THAT(d.message, HasSubstr("nesting deeper than " + std::to_string(core::kMaxNesting) + " levels"));
      EXPECT_EQ(d.loc.line, line) << d.message;
    }
  }
  // --set values are held to the same limit.
  const auto parsed = core::load_pipeline_string("nodes:\n  - {id: a, stage: test.camera}\n", data_dir() / "inline.yaml",
                                                 {"a.fps=" + std::string(100000, '[') + std::string(100000, ']')});
  ASSERT_EQ(parsed.diagnostics.size(), 1u);
  EXPECT_THAT(parsed.diagnostics[0].message, HasSubstr("nesting deeper than"));
}

TEST(YamlDocument, NestingUpToTheLimitLoads) {
  const size_t depth = core::kMaxNesting - 4;  // the document, nodes, the node and params hold it
  const auto parsed = parse("nodes:\n  - id: a\n    stage: test.camera\n    params: {fps: " + std::string(depth, '[') +
                            std::string(depth, ']') + "}\n");
  EXPECT_TRUE(parsed.diagnostics.empty()) << core::format_diagnostics(parsed.diagnostics);
}

class ExtendsNonPipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("vp-extends-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

TEST_F(ExtendsNonPipeline, IsRefusedNamingTheFileWithoutItsContent) {
  const std::vector<std::pair<std::string, std::string>> bases = {
      {"scene.yaml", "camera: {fx: 500, secret_token: 1}\nobjects: [sphere]\n"},
      {"notes.yaml", "secret_token plain text of a file that is no pipeline at all, " + std::string(500, 'x') + "\n"},
      {"list.yaml", "- secret_token\n- b\n"},
  };
  for (const auto& [name, text] : bases) {
    const fs::path base = write(name, text);
    const auto parsed = core::load_pipeline_string("extends: " + base.string() + "\n", dir_ / "derived.yaml");
    ASSERT_EQ(parsed.diagnostics.size(), 1u) << name << "\n" << core::format_diagnostics(parsed.diagnostics);
    const auto& d = parsed.diagnostics[0];
    EXPECT_EQ(d.kind, core::kind::kExtends) << name;
    EXPECT_EQ(d.loc.line, 1) << name;
    EXPECT_THAT(d.message, HasSubstr(base.string()));
    EXPECT_THAT(d.message, HasSubstr("not a pipeline file"));
    EXPECT_THAT(d.message, Not(HasSubstr("secret_token"))) << name;
  }
}

TEST(DiagnosticList, ListsTheFirstHundredThenCountsTheRest) {
  std::string yaml = "nodes:\n";
  for (int i = 0; i < 500; ++i) yaml += "  - {id: n" + std::to_string(i) + ", stage: no.such_stage}\n";
  core::Registry registry;
  register_test_stages(registry);
  const auto result = core::validate_pipeline(parse(yaml), registry);
  ASSERT_EQ(count_errors(result.diagnostics), 500u);
  const std::string text = core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), static_cast<long>(core::kMaxListedDiagnostics) + 1) << text;
  EXPECT_THAT(text, HasSubstr("... and 400 more errors"));
  EXPECT_EQ(core::diagnostics_to_json(result.diagnostics).size(), core::kMaxListedDiagnostics);
}

TEST(NearestName, VeryLongNamesGetNoSuggestionAndNoTable) {
  const std::string long_name(1 << 20, 'a');
  EXPECT_EQ(core::nearest_name(long_name, {long_name + "b", "abc"}), "");
  EXPECT_EQ(core::nearest_name("num_disparites", {"block_size", "num_disparities"}), "num_disparities");
  EXPECT_EQ(core::nearest_name("blcok_size", {"block_size", "num_disparities"}), "block_size");
  EXPECT_EQ(core::nearest_name("zzzz", {"block_size"}), "");
}

}  // namespace
}  // namespace visionpipe::test

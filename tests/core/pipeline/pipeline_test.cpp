// load_pipeline: document structure, source locations, extends/remove, --set overrides and the
// folder relative paths resolve against.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "pipeline_test_util.hpp"

namespace visionpipe::test {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

std::string data_path(const std::string& relative) { return (data_dir() / relative).lexically_normal().string(); }

const core::NodeDecl* find_decl(const core::PipelineDoc& doc, const std::string& id) {
  for (const auto& n : doc.nodes)
    if (n.id == id) return &n;
  return nullptr;
}

std::vector<std::string> ids_of(const core::PipelineDoc& doc) {
  std::vector<std::string> ids;
  for (const auto& n : doc.nodes) ids.push_back(n.id);
  return ids;
}

TEST(LoadPipeline, RecordsLocationsOfNodesStagesParamsAndInputs) {
  const auto parsed = core::load_pipeline(data_dir() / "stereo/base.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << core::format_diagnostics(parsed.diagnostics);
  EXPECT_EQ(parsed.doc.name, "stereo-bm");
  EXPECT_EQ(parsed.doc.description, "block matching on a rectified pair");
  EXPECT_EQ(parsed.doc.file, data_dir() / "stereo/base.yaml");
  EXPECT_EQ(ids_of(parsed.doc), (std::vector<std::string>{"left", "right", "rectify", "match", "view"}));

  const auto* match = find_decl(parsed.doc, "match");
  ASSERT_NE(match, nullptr);
  EXPECT_EQ(match->stage, "stereo.bm");
  EXPECT_EQ(match->loc.file, data_path("stereo/base.yaml"));
  EXPECT_EQ(match->loc.line, 14);
  EXPECT_EQ(match->loc.column, 5);
  EXPECT_EQ(match->stage_loc.line, 15);
  EXPECT_EQ(match->stage_loc.column, 12);
  const auto& block = match->params.at("block_size");
  EXPECT_EQ(block.value.as<int>(), 15);
  EXPECT_EQ(block.loc.line, 16);
  EXPECT_EQ(block.loc.column, 47);
  EXPECT_EQ(block.key_loc.column, 35);
  EXPECT_EQ(block.base_dir, data_dir() / "stereo");
  const auto& right = match->inputs.at("right");
  EXPECT_EQ(right.from_node, "rectify");
  EXPECT_EQ(right.from_port, "right");
  EXPECT_EQ(right.loc.line, 17);
  EXPECT_EQ(right.loc.column, 41);
  EXPECT_EQ(right.key_loc.column, 34);
}

TEST(LoadPipeline, MissingFileIsADiagnosticNotACrash) {
  const auto parsed = core::load_pipeline(data_dir() / "does_not_exist.yaml");
  ASSERT_EQ(parsed.diagnostics.size(), 1u);
  EXPECT_EQ(parsed.diagnostics[0].kind, core::kind::kBadStructure);
  EXPECT_THAT(parsed.diagnostics[0].message, HasSubstr("cannot read pipeline file"));
  EXPECT_THAT(parsed.diagnostics[0].message, HasSubstr("does_not_exist.yaml"));
}

struct StructureCase {
  std::string name;
  std::string yaml;
  std::string kind;
  std::string node_id;
  std::string key;
  int line;
  int column;
  std::string message_part;
};

void PrintTo(const StructureCase& c, std::ostream* os) { *os << c.name; }

class StructureTest : public ::testing::TestWithParam<StructureCase> {};

TEST_P(StructureTest, Reports) {
  const auto& c = GetParam();
  const auto parsed = core::load_pipeline_string(c.yaml, data_dir() / "inline.yaml");
  const std::string all = core::format_diagnostics(parsed.diagnostics);
  ASSERT_EQ(parsed.diagnostics.size(), 1u) << all;
  const auto& d = parsed.diagnostics[0];
  EXPECT_EQ(d.kind, c.kind) << all;
  EXPECT_EQ(d.node_id, c.node_id) << all;
  EXPECT_EQ(d.key, c.key) << all;
  EXPECT_EQ(d.loc.line, c.line) << all;
  EXPECT_EQ(d.loc.column, c.column) << all;
  EXPECT_THAT(d.message, HasSubstr(c.message_part)) << all;
}

const StructureCase kStructureCases[] = {
    {"empty_file", "", core::kind::kBadStructure, "", "", 1, 1, "empty"},
    {"top_level_list", "- a\n- b\n", core::kind::kBadStructure, "", "", 1, 1, "must be a mapping"},
    {"no_nodes", "name: x\n", core::kind::kBadStructure, "", "nodes", 1, 1, "no 'nodes' list"},
    {"nodes_not_list", "nodes: {a: 1}\n", core::kind::kBadStructure, "", "nodes", 1, 8, "must be a list"},
    {"node_not_mapping", "nodes:\n  - cam\n", core::kind::kBadStructure, "", "", 2, 5, "must be a mapping"},
    {"node_without_id", "nodes:\n  - stage: test.camera\n", core::kind::kBadStructure, "", "id", 2, 5,
     "no 'id'"},
    {"node_without_stage", "nodes:\n  - id: cam\n", core::kind::kBadStructure, "cam", "stage", 2, 5,
     "has no 'stage'"},
    {"id_with_dot", "nodes:\n  - {id: a.b, stage: test.camera}\n", core::kind::kBadStructure, "a.b", "id", 2, 10,
     "must not contain '.'"},
    {"field_twice", "nodes:\n  - id: cam\n    stage: test.camera\n    stage: test.filter\n",
     core::kind::kBadStructure, "cam", "stage", 4, 5, "given twice"},
    {"param_twice", "nodes:\n  - id: cam\n    stage: test.camera\n    params:\n      fps: 1\n      fps: 2\n",
     core::kind::kBadStructure, "cam", "fps", 6, 7, "given twice (first at"},
    {"inputs_not_mapping", "nodes:\n  - {id: v, stage: test.recorder, inputs: [cam.image]}\n",
     core::kind::kBadStructure, "v", "inputs", 2, 43, "'inputs' must be a mapping"},
    {"input_two_dots", "nodes:\n  - {id: v, stage: test.recorder, inputs: {in: a.b.c}}\n",
     core::kind::kBadStructure, "v", "in", 2, 48, "must be written 'node.port'"},
    {"stage_not_text", "nodes:\n  - {id: v, stage: [a]}\n", core::kind::kBadStructure, "v", "stage", 2, 20,
     "expected a text value"},
    {"remove_not_list", "extends: kinds/good.yaml\nremove: save\n", core::kind::kBadStructure, "", "remove", 2, 9,
     "must be a list of node ids"},
};

INSTANTIATE_TEST_SUITE_P(Structure, StructureTest, ::testing::ValuesIn(kStructureCases),
                         [](const auto& info) { return info.param.name; });

// --- extends -------------------------------------------------------------------------------------

class ExtendsTest : public PipelineTest {};

TEST_F(ExtendsTest, SwappingTheMatcherIsOneLine) {
  const auto result = validate_file("stereo/sgbm.yaml");
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(result.pipeline.name, "stereo-sgbm");
  EXPECT_EQ(result.pipeline.description, "block matching on a rectified pair");  // inherited
  const auto& match = node(result.pipeline, "match");
  EXPECT_EQ(match.stage->info.name, "stereo.sgbm");
  // BM's block_size 15 did not carry over (it is outside SGBM's [1, 11]): SGBM's default holds.
  EXPECT_EQ(std::get<std::int64_t>(match.params.at("block_size")), 5);
  EXPECT_EQ(std::get<std::string>(match.params.at("mode")), "sgbm");
  // Inputs were kept.
  ASSERT_EQ(match.inputs.size(), 2u);
  EXPECT_EQ(result.pipeline.nodes[match.inputs[0].from_node].id, "rectify");
  // Node order is the base's.
  std::vector<std::string> ids;
  for (const auto& n : result.pipeline.nodes) ids.push_back(n.id);
  EXPECT_EQ(ids, (std::vector<std::string>{"left", "right", "rectify", "match", "view"}));
  // The replaced node points at the derived file.
  EXPECT_EQ(match.loc.file, data_path("stereo/sgbm.yaml"));
  EXPECT_EQ(match.loc.line, 5);
}

TEST_F(ExtendsTest, SameStageMergesParamsKeyByKey) {
  const auto parsed = core::load_pipeline(data_dir() / "stereo/merge.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << core::format_diagnostics(parsed.diagnostics);
  EXPECT_EQ(parsed.doc.name, "stereo-bm");
  const auto* match = find_decl(parsed.doc, "match");
  ASSERT_NE(match, nullptr);
  EXPECT_EQ(match->stage, "stereo.bm");
  EXPECT_EQ(match->params.at("block_size").value.as<int>(), 21);
  EXPECT_EQ(match->params.at("block_size").loc.file, data_path("stereo/merge.yaml"));
  EXPECT_EQ(match->params.at("num_disparities").value.as<int>(), 64);
  EXPECT_EQ(match->params.at("num_disparities").loc.file, data_path("stereo/base.yaml"));
  EXPECT_EQ(match->inputs.size(), 2u);

  const auto result = core::validate_pipeline(parsed, registry_, without_file_checks());
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(std::get<std::int64_t>(node(result.pipeline, "match").params.at("block_size")), 21);
}

TEST_F(ExtendsTest, AddsAndRemovesNodes) {
  const auto parsed = core::load_pipeline(data_dir() / "stereo/add_remove.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << core::format_diagnostics(parsed.diagnostics);
  EXPECT_EQ(ids_of(parsed.doc), (std::vector<std::string>{"left", "right", "rectify", "match", "save"}));
  EXPECT_TRUE(core::validate_pipeline(parsed, registry_, without_file_checks()).ok());
}

TEST_F(ExtendsTest, ReplacedStageMergesInputsPortByPort) {
  const auto parsed = core::load_pipeline_string(R"(
extends: stereo/base.yaml
nodes:
  - id: match
    stage: stereo.sgbm
    inputs: {right: left.image}
)",
                                                 data_dir() / "inline.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << core::format_diagnostics(parsed.diagnostics);
  const auto* match = find_decl(parsed.doc, "match");
  EXPECT_EQ(match->inputs.at("left").from_node, "rectify");
  EXPECT_EQ(match->inputs.at("right").from_node, "left");
  EXPECT_TRUE(match->params.empty());
}

TEST_F(ExtendsTest, MissingBasePointsAtTheExtendsKey) {
  const auto parsed = core::load_pipeline(data_dir() / "extends/missing_base.yaml");
  ASSERT_EQ(parsed.diagnostics.size(), 1u) << core::format_diagnostics(parsed.diagnostics);
  const auto& d = parsed.diagnostics[0];
  EXPECT_EQ(d.kind, core::kind::kExtends);
  EXPECT_EQ(d.key, "extends");
  EXPECT_EQ(d.loc.file, data_path("extends/missing_base.yaml"));
  EXPECT_EQ(d.loc.line, 2);
  EXPECT_EQ(d.loc.column, 1);
  EXPECT_THAT(d.message, HasSubstr(data_path("extends/nowhere.yaml")));
  EXPECT_THAT(d.message, HasSubstr("no such file"));
  EXPECT_EQ(parsed.doc.name, "orphan");
}

TEST_F(ExtendsTest, LoopIsReportedWithTheChain) {
  const auto parsed = core::load_pipeline(data_dir() / "extends/loop_a.yaml");
  ASSERT_EQ(parsed.diagnostics.size(), 1u) << core::format_diagnostics(parsed.diagnostics);
  const auto& d = parsed.diagnostics[0];
  EXPECT_EQ(d.kind, core::kind::kExtends);
  EXPECT_EQ(d.loc.file, data_path("extends/loop_b.yaml"));
  EXPECT_EQ(d.loc.line, 2);
  EXPECT_EQ(d.loc.column, 1);
  EXPECT_EQ(d.message, "extends loop: " + data_path("extends/loop_a.yaml") + " -> " +
                           data_path("extends/loop_b.yaml") + " -> " + data_path("extends/loop_a.yaml"));
  // What was loaded before the loop still counts.
  EXPECT_EQ(parsed.doc.name, "b");
}

TEST_F(ExtendsTest, SelfExtendIsALoop) {
  const auto parsed = core::load_pipeline_string("extends: inline.yaml\n", data_dir() / "inline.yaml");
  ASSERT_EQ(parsed.diagnostics.size(), 1u);
  EXPECT_EQ(parsed.diagnostics[0].kind, core::kind::kExtends);
  EXPECT_THAT(parsed.diagnostics[0].message, HasSubstr("extends loop"));
}

TEST_F(ExtendsTest, RemovingAnUnknownNodeIsDangling) {
  const auto parsed = core::load_pipeline(data_dir() / "extends/remove_unknown.yaml");
  ASSERT_EQ(parsed.diagnostics.size(), 1u) << core::format_diagnostics(parsed.diagnostics);
  const auto& d = parsed.diagnostics[0];
  EXPECT_EQ(d.kind, core::kind::kDanglingReference);
  EXPECT_EQ(d.node_id, "veiw");
  EXPECT_EQ(d.key, "remove");
  EXPECT_EQ(d.loc.line, 2);
  EXPECT_EQ(d.loc.column, 16);
  EXPECT_THAT(d.message, HasSubstr("did you mean view?"));
  EXPECT_EQ(find_decl(parsed.doc, "view"), nullptr);  // the valid entry was applied
}

TEST_F(ExtendsTest, OverrideOfAMisspeltNodeSuggestsTheInheritedOne) {
  const auto parsed = core::load_pipeline(data_dir() / "extends/no_stage.yaml");
  ASSERT_EQ(parsed.diagnostics.size(), 1u) << core::format_diagnostics(parsed.diagnostics);
  EXPECT_EQ(parsed.diagnostics[0].kind, core::kind::kBadStructure);
  EXPECT_EQ(parsed.diagnostics[0].node_id, "mach");
  EXPECT_THAT(parsed.diagnostics[0].message, HasSubstr("overrides no inherited node; did you mean match?"));
  // The validator does not report the empty stage a second time.
  const auto result = core::validate_pipeline(parsed, registry_, without_file_checks());
  EXPECT_EQ(count_errors(result.diagnostics), 1u) << core::format_diagnostics(result.diagnostics);
}

TEST_F(ExtendsTest, RemovedNodeLeavesItsConsumersDangling) {
  const auto result = validate_text("extends: stereo/base.yaml\nremove: [rectify]\n");
  const core::Diagnostic* d = find_diagnostic(result.diagnostics, core::kind::kDanglingReference, "match", "left");
  ASSERT_NE(d, nullptr) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(d->loc.file, data_path("stereo/base.yaml"));
  EXPECT_EQ(d->loc.line, 17);
}

TEST_F(ExtendsTest, TwoLevels) {
  const auto result = validate_file("variants/chain.yaml");
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(result.pipeline.description, "two levels of extends");
  EXPECT_EQ(std::get<std::string>(node(result.pipeline, "match").params.at("mode")), "hh");
  EXPECT_EQ(std::get<std::string>(node(result.pipeline, "rectify").params.at("calibration")),
            data_path("variants/calib/other.yml"));
}

// --- relative paths ------------------------------------------------------------------------------

TEST_F(PipelineTest, RelativePathsResolveAgainstTheFolderOfTheFileThatWroteThem) {
  const auto result = validate_file("variants/derived.yaml");
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  // Written in stereo/base.yaml.
  EXPECT_EQ(std::get<std::string>(node(result.pipeline, "left").params.at("pattern")),
            data_path("stereo/images/left/*.png"));
  // Written in variants/derived.yaml.
  EXPECT_EQ(std::get<std::string>(node(result.pipeline, "rectify").params.at("calibration")),
            data_path("variants/calib/other.yml"));
  // The base alone resolves its own value beside itself.
  const auto base = validate_file("stereo/base.yaml");
  ASSERT_TRUE(base.ok());
  EXPECT_EQ(std::get<std::string>(node(base.pipeline, "rectify").params.at("calibration")),
            data_path("stereo/calib/stereo.yml"));
}

// --- --set ---------------------------------------------------------------------------------------

TEST_F(PipelineTest, SetOverridesAnIntParamWithItsCommandLineLocation) {
  const auto parsed = core::load_pipeline(data_dir() / "stereo/base.yaml", {"view.x=1", "match.num_disparities=128"});
  const auto& setting = find_decl(parsed.doc, "match")->params.at("num_disparities");
  EXPECT_EQ(setting.loc.file, "<command line>");
  EXPECT_EQ(setting.loc.line, 2);     // the second --set
  EXPECT_EQ(setting.loc.column, 23);  // where its value starts
  EXPECT_EQ(setting.key_loc.column, 7);

  const auto result = core::validate_pipeline(
      core::load_pipeline(data_dir() / "stereo/base.yaml", {"match.num_disparities=128"}), registry_,
      without_file_checks());
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(std::get<std::int64_t>(node(result.pipeline, "match").params.at("num_disparities")), 128);
  // The other parameters of the node are untouched.
  EXPECT_EQ(std::get<std::int64_t>(node(result.pipeline, "match").params.at("block_size")), 15);
}

TEST_F(PipelineTest, SetAppliesAfterExtends) {
  const auto result = validate_file("stereo/sgbm.yaml", {"match.mode=3way", "match.block_size=7"});
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(std::get<std::string>(node(result.pipeline, "match").params.at("mode")), "3way");
  EXPECT_EQ(std::get<std::int64_t>(node(result.pipeline, "match").params.at("block_size")), 7);
}

TEST_F(PipelineTest, SetParsesTheValueAsYaml) {
  const auto result = validate_file("kinds/good.yaml",
                                    {"save.sizes=[3, 4]", "save.weights=[1, 0.25]", "left.color=true",
                                     "save.labels=[a, b]", "left.fps=12.5"});
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  const auto& save = node(result.pipeline, "save").params;
  EXPECT_EQ(std::get<std::vector<std::int64_t>>(save.at("sizes")), (std::vector<std::int64_t>{3, 4}));
  EXPECT_EQ(std::get<std::vector<double>>(save.at("weights")), (std::vector<double>{1.0, 0.25}));
  EXPECT_EQ(std::get<std::vector<std::string>>(save.at("labels")), (std::vector<std::string>{"a", "b"}));
  EXPECT_TRUE(std::get<bool>(node(result.pipeline, "left").params.at("color")));
  EXPECT_DOUBLE_EQ(std::get<double>(node(result.pipeline, "left").params.at("fps")), 12.5);
}

TEST_F(PipelineTest, SetPathResolvesAgainstTheCurrentDirectory) {
  const auto result = validate_file("kinds/good.yaml", {"left.pattern=shots/*.png"});
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(std::get<std::string>(node(result.pipeline, "left").params.at("pattern")),
            (fs::current_path() / "shots/*.png").lexically_normal().string());
}

TEST_F(PipelineTest, SetValueIsCheckedLikeAWrittenOne) {
  const auto result = validate_file("kinds/good.yaml", {"match.num_disparities=[1, 2]", "match.blok_size=5"});
  const auto* wrong = find_diagnostic(result.diagnostics, core::kind::kWrongType, "match", "num_disparities");
  ASSERT_NE(wrong, nullptr) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(wrong->loc.str(), "<command line>:1:23");
  EXPECT_EQ(wrong->message, "expected int, got a list");
  const auto* unknown = find_diagnostic(result.diagnostics, core::kind::kUnknownKey, "match", "blok_size");
  ASSERT_NE(unknown, nullptr);
  EXPECT_EQ(unknown->loc.str(), "<command line>:2:7");
  EXPECT_THAT(unknown->message, HasSubstr("did you mean block_size?"));
}

struct OverrideCase {
  std::string name;
  std::string text;
  std::string kind;
  std::string node_id;
  std::string key;
  int column;
  std::string message_part;
};

void PrintTo(const OverrideCase& c, std::ostream* os) { *os << c.name; }

class BadOverrideTest : public ::testing::TestWithParam<OverrideCase> {};

TEST_P(BadOverrideTest, Reports) {
  const auto& c = GetParam();
  const auto parsed = core::load_pipeline(data_dir() / "kinds/good.yaml", {"match.block_size=7", c.text});
  const std::string all = core::format_diagnostics(parsed.diagnostics);
  ASSERT_EQ(parsed.diagnostics.size(), 1u) << all;
  const auto& d = parsed.diagnostics[0];
  EXPECT_EQ(d.kind, c.kind);
  EXPECT_EQ(d.node_id, c.node_id);
  EXPECT_EQ(d.key, c.key);
  EXPECT_EQ(d.loc.file, "<command line>");
  EXPECT_EQ(d.loc.line, 2);
  EXPECT_EQ(d.loc.column, c.column);
  EXPECT_THAT(d.message, HasSubstr(c.message_part)) << all;
}

const OverrideCase kOverrideCases[] = {
    {"no_equals", "match.block_size", core::kind::kBadOverride, "", "", 1, "expects node.key=value"},
    {"no_dot", "match=3", core::kind::kBadOverride, "", "", 1, "expects node.key=value"},
    {"empty_node", ".block_size=3", core::kind::kBadOverride, "", "", 1, "expects node.key=value"},
    {"two_dots", "match.a.b=3", core::kind::kBadOverride, "", "", 1, "expects node.key=value"},
    {"no_value", "match.block_size=", core::kind::kBadOverride, "match", "block_size", 17, "has no value"},
    {"bad_yaml", "match.block_size=[1, 2", core::kind::kBadOverride, "match", "block_size", 18,
     "the value is not valid YAML"},
    {"unknown_node", "mtch.block_size=5", core::kind::kDanglingReference, "mtch", "block_size", 1,
     "names node 'mtch', which the pipeline does not have; did you mean match?"},
};

INSTANTIATE_TEST_SUITE_P(Set, BadOverrideTest, ::testing::ValuesIn(kOverrideCases),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace visionpipe::test

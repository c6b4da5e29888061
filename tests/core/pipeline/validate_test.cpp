// validate_pipeline: one case per diagnostic kind (kind, node, key, line, column), all errors
// reported together, suggestions, topological order, plugin load errors, JSON output.
#include <algorithm>
#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "pipeline_test_util.hpp"

namespace visionpipe::test {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

struct KindCase {
  std::string name;  // test name
  std::string fixture;
  std::vector<std::string> overrides;
  std::string kind;
  std::string node_id;
  std::string key;
  int line;
  int column;
  std::string message_part;
  size_t errors = 1;         // every error the fixture causes (most cause exactly one)
  bool command_line = false;  // the location is the --set, not the fixture
};

void PrintTo(const KindCase& c, std::ostream* os) { *os << c.name; }

class DiagnosticKindTest : public PipelineTest, public ::testing::WithParamInterface<KindCase> {};

TEST_P(DiagnosticKindTest, ReportsKindNodeKeyLineAndColumn) {
  const KindCase& c = GetParam();
  const auto result = validate_file("kinds/" + c.fixture, c.overrides);
  const std::string all = core::format_diagnostics(result.diagnostics);
  EXPECT_FALSE(result.ok());
  EXPECT_EQ(count_errors(result.diagnostics), c.errors) << all;
  const core::Diagnostic* d = find_diagnostic(result.diagnostics, c.kind);
  ASSERT_NE(d, nullptr) << "no " << c.kind << " in:\n" << all;
  EXPECT_EQ(d->node_id, c.node_id) << all;
  EXPECT_EQ(d->key, c.key) << all;
  EXPECT_EQ(d->loc.line, c.line) << all;
  EXPECT_EQ(d->loc.column, c.column) << all;
  if (c.command_line)
    EXPECT_EQ(d->loc.file, "<command line>");
  else
    EXPECT_EQ(fs::path(d->loc.file), (data_dir() / "kinds" / c.fixture).lexically_normal());
  EXPECT_THAT(d->message, HasSubstr(c.message_part)) << all;
}

const KindCase kKindCases[] = {
    {"yaml_syntax", "yaml_syntax.yaml", {}, core::kind::kYamlSyntax, "", "", 5, 42, "invalid YAML"},
    {"bad_structure", "bad_structure.yaml", {}, core::kind::kBadStructure, "cam", "params", 4, 13,
     "'params' must be a mapping"},
    // The rejected binding also leaves the required input unconnected.
    {"bad_structure_input", "bad_input_spelling.yaml", {}, core::kind::kBadStructure, "view", "in", 6, 18,
     "must be written 'node.port'", 2},
    {"extends", "extends.yaml", {}, core::kind::kExtends, "", "extends", 2, 1, "missing.yaml"},
    {"bad_override", "good.yaml", {"match.num_disparities"}, core::kind::kBadOverride, "", "", 1, 1,
     "--set expects node.key=value", 1, true},
    {"unknown_stage", "unknown_stage.yaml", {}, core::kind::kUnknownStage, "match", "stage", 7, 12,
     "unknown stage 'stereo.sgmb'; did you mean stereo.sgbm?"},
    {"unknown_key_param", "unknown_key_param.yaml", {}, core::kind::kUnknownKey, "match", "num_disparites", 8, 14,
     "did you mean num_disparities?"},
    {"unknown_key_field", "unknown_key_field.yaml", {}, core::kind::kUnknownKey, "cam", "param", 4, 5,
     "did you mean params?"},
    {"unknown_key_top", "unknown_key_top.yaml", {}, core::kind::kUnknownKey, "", "descripton", 2, 1,
     "did you mean description?"},
    {"wrong_type", "wrong_type.yaml", {}, core::kind::kWrongType, "match", "num_disparities", 9, 24,
     "expected int, got 3.5"},
    {"out_of_range", "out_of_range.yaml", {}, core::kind::kOutOfRange, "match", "num_disparities", 9, 24,
     "must be in [16, 1024], got 2000"},
    {"out_of_range_check", "out_of_range_check.yaml", {}, core::kind::kOutOfRange, "match", "num_disparities", 8,
     31, "must be a multiple of 16, got 100"},
    {"out_of_range_enum", "out_of_range_enum.yaml", {}, core::kind::kOutOfRange, "match", "mode", 8, 20,
     "must be one of sgbm, hh, 3way, got 'sgmb'; did you mean sgbm?"},
    {"out_of_range_cross", "out_of_range_cross.yaml", {}, core::kind::kOutOfRange, "match", "p2", 10, 11,
     "must be larger than p1 (10), got 5"},
    {"missing_param", "missing_param.yaml", {}, core::kind::kMissingParam, "rectify", "calibration", 6, 5,
     "required parameter 'calibration' (path) is not set"},
    {"missing_input", "missing_input.yaml", {}, core::kind::kMissingInput, "match", "right", 4, 5,
     "required input 'right' (image)"},
    {"unknown_port_input", "unknown_port.yaml", {}, core::kind::kUnknownPort, "save", "mask_", 6, 32,
     "has no input 'mask_' (inputs: image, mask); did you mean mask?"},
    {"unknown_port_output", "unknown_port_output.yaml", {}, core::kind::kUnknownPort, "match", "right", 12, 41,
     "has no output 'rigth' (outputs: left, right); did you mean right?"},
    {"type_mismatch", "type_mismatch.yaml", {}, core::kind::kTypeMismatch, "save", "image", 11, 21,
     "input 'image' takes 'image', but match.disparity produces 'disparity'"},
    {"dangling_reference", "dangling_reference.yaml", {}, core::kind::kDanglingReference, "match", "left", 8, 20,
     "names node 'lefft', which does not exist; did you mean left?"},
    {"duplicate_id", "duplicate_id.yaml", {}, core::kind::kDuplicateId, "cam", "id", 7, 5,
     "duplicate_id.yaml:2:5 and at"},
    // Two separate cycles, each reported once; the node behind one is not.
    {"cycle", "cycle.yaml", {}, core::kind::kCycle, "sharpen", "image", 6, 21, "sharpen -> blur -> sharpen", 2},
    // Every node having inputs implies a cycle (or a dangling input) as well.
    {"no_source", "no_source.yaml", {}, core::kind::kNoSource, "", "", 0, 0, "no node is a source", 2},
};

INSTANTIATE_TEST_SUITE_P(Kinds, DiagnosticKindTest, ::testing::ValuesIn(kKindCases),
                         [](const auto& info) { return info.param.name; });

TEST_F(PipelineTest, GoodPipelineHasNoDiagnostics) {
  const auto result = validate_file("kinds/good.yaml");
  EXPECT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  EXPECT_TRUE(result.diagnostics.empty());
  EXPECT_EQ(result.pipeline.name, "good");
  ASSERT_EQ(result.pipeline.nodes.size(), 4u);
}

TEST_F(PipelineTest, ReportsEveryErrorNotJustTheFirst) {
  const auto result = validate_file("kinds/many_errors.yaml");
  const std::string all = core::format_diagnostics(result.diagnostics);
  struct Expected {
    const char* kind;
    const char* node;
    const char* key;
    int line;
    int column;
  };
  const Expected expected[] = {
      {core::kind::kDuplicateId, "left", "id", 15, 5},
      {core::kind::kOutOfRange, "left", "fps", 5, 19},
      {core::kind::kUnknownKey, "left", "colour", 5, 25},
      {core::kind::kUnknownStage, "right", "stage", 7, 12},
      {core::kind::kWrongType, "match", "num_disparities", 10, 31},
      {core::kind::kOutOfRange, "match", "block_size", 10, 48},
      {core::kind::kUnknownPort, "match", "rigt", 11, 32},
      {core::kind::kMissingInput, "match", "right", 8, 5},
      {core::kind::kTypeMismatch, "save", "image", 14, 21},
  };
  EXPECT_EQ(count_errors(result.diagnostics), std::size(expected)) << all;
  for (const auto& e : expected) {
    const core::Diagnostic* d = find_diagnostic(result.diagnostics, e.kind, e.node, e.key);
    ASSERT_NE(d, nullptr) << e.kind << " " << e.node << "." << e.key << " missing from:\n" << all;
    EXPECT_EQ(d->loc.line, e.line) << format_diagnostic(*d);
    EXPECT_EQ(d->loc.column, e.column) << format_diagnostic(*d);
  }
  EXPECT_THAT(find_diagnostic(result.diagnostics, core::kind::kUnknownStage)->message,
              HasSubstr("did you mean test.camera?"));
  EXPECT_THAT(find_diagnostic(result.diagnostics, core::kind::kUnknownKey)->message,
              HasSubstr("did you mean color?"));
  EXPECT_THAT(find_diagnostic(result.diagnostics, core::kind::kUnknownPort)->message,
              HasSubstr("did you mean right?"));
  EXPECT_THAT(find_diagnostic(result.diagnostics, core::kind::kOutOfRange, "match")->message,
              HasSubstr("must be in [5, 255], got 4"));
}

TEST_F(PipelineTest, SuggestsOnlyPlausibleNames) {
  const auto result = validate_text(R"(
nodes:
  - id: cam
    stage: totally.different
    params: {xyz: 1}
)");
  const core::Diagnostic* stage = find_diagnostic(result.diagnostics, core::kind::kUnknownStage);
  ASSERT_NE(stage, nullptr);
  EXPECT_EQ(stage->message, "unknown stage 'totally.different'");
}

TEST_F(PipelineTest, SuggestsParameterNameAndListsTheStagesParameters) {
  const auto result = validate_text(R"(
nodes:
  - {id: cam, stage: test.camera, params: {fsp: 30}}
)");
  const core::Diagnostic* d = find_diagnostic(result.diagnostics, core::kind::kUnknownKey, "cam", "fsp");
  ASSERT_NE(d, nullptr) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(d->message,
            "stage test.camera has no parameter 'fsp' (parameters: pattern, color, fps, mode); did you mean fps?");
}

TEST_F(PipelineTest, CycleNamesEveryNodeOnItOnce) {
  const auto result = validate_file("kinds/cycle.yaml");
  std::vector<const core::Diagnostic*> cycles;
  for (const auto& d : result.diagnostics)
    if (d.kind == core::kind::kCycle) cycles.push_back(&d);
  ASSERT_EQ(cycles.size(), 2u) << core::format_diagnostics(result.diagnostics);
  EXPECT_THAT(cycles[0]->message, HasSubstr("sharpen -> blur -> sharpen"));
  EXPECT_THAT(cycles[1]->message, HasSubstr("loop -> loop"));
  EXPECT_EQ(cycles[1]->node_id, "loop");
  EXPECT_EQ(cycles[1]->loc.line, 15);
  EXPECT_EQ(cycles[1]->loc.column, 21);
  for (const auto* d : cycles) EXPECT_THAT(d->message, ::testing::Not(HasSubstr("after")));
}

TEST_F(PipelineTest, TopologicalOrderIsStableAndInputsPointBackwards) {
  const auto result = validate_file("order/shuffled.yaml");
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  std::vector<std::string> ids;
  for (const auto& n : result.pipeline.nodes) ids.push_back(n.id);
  // Ready at first: cam_b, cam_a (file order). cam_b frees blur, which comes before cam_a; cam_a
  // frees sink and log, in file order.
  EXPECT_EQ(ids, (std::vector<std::string>{"cam_b", "blur", "cam_a", "sink", "log"}));
  for (size_t i = 0; i < result.pipeline.nodes.size(); ++i) {
    for (const auto& input : result.pipeline.nodes[i].inputs) EXPECT_LT(input.from_node, i);
  }
  const auto& sink = node(result.pipeline, "sink");
  ASSERT_EQ(sink.inputs.size(), 2u);
  EXPECT_EQ(sink.inputs[0].port, "image");
  EXPECT_EQ(result.pipeline.nodes[sink.inputs[0].from_node].id, "blur");
  EXPECT_EQ(sink.inputs[0].from_port, "image");
  EXPECT_EQ(sink.inputs[1].port, "mask");
  EXPECT_EQ(result.pipeline.nodes[sink.inputs[1].from_node].id, "cam_a");
  EXPECT_EQ(sink.stage->info.name, "test.writer");
}

TEST_F(PipelineTest, FillsDefaultsAndResolvesPaths) {
  core::ValidateOptions options = without_file_checks();
  options.output_dir = "/tmp/vp-out";
  const auto result = validate_file("kinds/good.yaml", {}, options);
  ASSERT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
  const auto& match = node(result.pipeline, "match").params;
  EXPECT_EQ(std::get<std::int64_t>(match.at("num_disparities")), 64);
  EXPECT_EQ(std::get<std::int64_t>(match.at("block_size")), 15);
  const auto& save = node(result.pipeline, "save").params;
  EXPECT_EQ(std::get<std::string>(save.at("path")), "/tmp/vp-out/frames");
  EXPECT_EQ(std::get<std::vector<std::int64_t>>(save.at("sizes")), (std::vector<std::int64_t>{1, 2}));
  // An empty default path stays empty: "not given", not "the pipeline's folder".
  EXPECT_EQ(std::get<std::string>(node(result.pipeline, "left").params.at("pattern")), "");
}

TEST_F(PipelineTest, AnyInputAcceptsEveryType) {
  const auto result = validate_text(R"(
nodes:
  - {id: left, stage: test.camera}
  - {id: right, stage: test.camera}
  - {id: match, stage: stereo.bm, inputs: {left: left.image, right: right.image}}
  - {id: rec, stage: test.recorder, inputs: {in: match.disparity}}
)");
  EXPECT_TRUE(result.ok()) << core::format_diagnostics(result.diagnostics);
}

TEST_F(PipelineTest, PluginLoadErrorsBecomeDiagnostics) {
  // A second registration of a name is refused by the registry and recorded as a load error.
  RegistryRegistrar registrar(registry_);
  registrar.add<Camera>();
  ASSERT_FALSE(registry_.errors().empty());
  const auto result = validate_file("kinds/good.yaml");
  const core::Diagnostic* d = find_diagnostic(result.diagnostics, core::kind::kPluginLoad);
  ASSERT_NE(d, nullptr) << core::format_diagnostics(result.diagnostics);
  EXPECT_THAT(d->message, HasSubstr("test.camera"));
  EXPECT_EQ(d->loc.line, 0);
  EXPECT_FALSE(result.ok());
}

TEST_F(PipelineTest, DiagnosticsAsJson) {
  const auto result = validate_file("kinds/out_of_range.yaml");
  const nlohmann::json json = core::diagnostics_to_json(result.diagnostics);
  ASSERT_TRUE(json.is_array());
  ASSERT_EQ(json.size(), 1u);
  const auto& d = json[0];
  EXPECT_EQ(d["severity"], "error");
  EXPECT_EQ(d["kind"], "out_of_range");
  EXPECT_EQ(d["file"], (data_dir() / "kinds/out_of_range.yaml").lexically_normal().string());
  EXPECT_EQ(d["line"], 9);
  EXPECT_EQ(d["column"], 24);
  EXPECT_EQ(d["node"], "match");
  EXPECT_EQ(d["key"], "num_disparities");
  EXPECT_EQ(d["message"], "must be in [16, 1024], got 2000");
  // Round-trips through text, as `validate --format json` prints it.
  EXPECT_EQ(nlohmann::json::parse(json.dump()), json);
}

TEST_F(PipelineTest, FormattedDiagnosticNamesFileLineNodeAndKey) {
  const auto result = validate_file("kinds/wrong_type.yaml");
  ASSERT_EQ(result.diagnostics.size(), 1u);
  EXPECT_EQ(core::format_diagnostic(result.diagnostics[0]),
            (data_dir() / "kinds/wrong_type.yaml").lexically_normal().string() +
                ":9:24: error: node 'match', key 'num_disparities': expected int, got 3.5 [wrong_type]");
}

// --- input files ------------------------------------------------------------------------------------

class InputFiles : public PipelineTest {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("vp-input-files-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_ / "images");
    std::ofstream(dir_ / "images" / "a.png") << "x";
    std::ofstream(dir_ / "calib.yml") << "x";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  core::ValidationResult validate_here(const std::string& yaml, bool check = true) {
    core::ValidateOptions options;
    options.check_input_files = check;
    return core::validate_pipeline(core::load_pipeline_string(yaml, dir_ / "p.yaml"), registry_, options);
  }
  std::filesystem::path dir_;
};

TEST_F(InputFiles, AGlobMatchingNothingIsAnErrorAtTheKey) {
  const auto result = validate_here("nodes:\n  - id: camera\n    stage: test.camera\n    params: {pattern: images/*.jpg}\n");
  ASSERT_EQ(result.diagnostics.size(), 1u) << core::format_diagnostics(result.diagnostics);
  const auto& d = result.diagnostics[0];
  EXPECT_EQ(d.kind, core::kind::kMissingFile);
  EXPECT_EQ(d.node_id, "camera");
  EXPECT_EQ(d.key, "pattern");
  EXPECT_EQ(d.loc.line, 4);
  EXPECT_EQ(d.loc.column, 23);
  EXPECT_EQ(d.message, "no file matches '" + (dir_ / "images/*.jpg").string() + "'");
}

TEST_F(InputFiles, AMissingFileIsAnErrorAnExistingOneAndAnEmptyPathAreNot) {
  const std::string yaml =
      "nodes:\n"
      "  - {id: left, stage: test.camera, params: {pattern: images/*.png}}\n"
      "  - {id: right, stage: test.camera, params: {pattern: ''}}\n"
      "  - id: rectify\n"
      "    stage: test.rectify\n"
      "    params: {calibration: calib.yaml}\n"
      "    inputs: {left: left.image, right: right.image}\n"
      "  - id: save\n"
      "    stage: test.writer\n"
      "    params: {overlays: [calib.yml, images/b.png]}\n"
      "    inputs: {image: rectify.left}\n";
  const auto result = validate_here(yaml);
  ASSERT_EQ(count_errors(result.diagnostics), 2u) << core::format_diagnostics(result.diagnostics);
  const auto* calibration = find_diagnostic(result.diagnostics, core::kind::kMissingFile, "rectify", "calibration");
  ASSERT_NE(calibration, nullptr);
  EXPECT_EQ(calibration->message, "'" + (dir_ / "calib.yaml").string() + "' does not exist");
  EXPECT_EQ(calibration->loc.line, 6);
  const auto* overlay = find_diagnostic(result.diagnostics, core::kind::kMissingFile, "save", "overlays");
  ASSERT_NE(overlay, nullptr);
  EXPECT_EQ(overlay->message, "element 2: '" + (dir_ / "images/b.png").string() + "' does not exist");
  // Validating for another machine: nothing is looked up.
  EXPECT_TRUE(validate_here(yaml, /*check=*/false).ok());
}

TEST_F(InputFiles, APathTheStageMarksMayNotExistIsNotChecked) {
  const auto result =
      validate_here("nodes:\n  - {id: detect, stage: test.model, params: {model: out/model.json, names: names.txt}}\n");
  ASSERT_EQ(result.diagnostics.size(), 1u) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(result.diagnostics[0].key, "names");
}

TEST_F(InputFiles, ASetOverrideIsCheckedAtTheCommandLine) {
  const auto parsed = core::load_pipeline_string("nodes:\n  - {id: camera, stage: test.camera, params: {pattern: images/*.png}}\n",
                                                 dir_ / "p.yaml", {"camera.pattern=" + (dir_ / "none/*.png").string()});
  const auto result = core::validate_pipeline(parsed, registry_);
  ASSERT_EQ(result.diagnostics.size(), 1u) << core::format_diagnostics(result.diagnostics);
  EXPECT_EQ(result.diagnostics[0].loc.file, "<command line>");
  EXPECT_EQ(result.diagnostics[0].kind, core::kind::kMissingFile);
}

}  // namespace
}  // namespace visionpipe::test

// Subgraphs: a file of nodes used as one node, once or per `for_each` entry, nested, with its
// parameters substituted and its inputs and outputs wired; every mistake named at its file:line.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

std::vector<std::string> ids_of(const core::PipelineDoc& doc) {
  std::vector<std::string> ids;
  for (const auto& n : doc.nodes) ids.push_back(n.id);
  return ids;
}

std::string messages(const std::vector<core::Diagnostic>& diagnostics) { return core::format_diagnostics(diagnostics); }

std::filesystem::path data_dir() {
  return std::filesystem::path(VISIONPIPE_SOURCE_DIR) / "tests" / "core" / "pipeline" / "data";
}

// The stages of the test plugin (test.counter, test.scale, test.add, test.record).
class SubgraphTest : public ::testing::Test {
 protected:
  SubgraphTest() { registry_.load_file(std::filesystem::path(VISIONPIPE_TEST_PLUGIN_DIR) / "visionpipe-test.so"); }
  static core::ValidateOptions without_file_checks() {
    core::ValidateOptions options;
    options.check_input_files = false;
    return options;
  }
  core::ValidationResult validate_file(const std::string& relative, const std::vector<std::string>& overrides = {}) {
    return core::validate_pipeline(core::load_pipeline(data_dir() / relative, overrides), registry_, without_file_checks());
  }
  core::ValidationResult validate_text(const std::string& yaml) {
    return core::validate_pipeline(core::load_pipeline_string(yaml, data_dir() / "inline.yaml"), registry_,
                                   without_file_checks());
  }
  core::Registry registry_;
};

// x = 1, 2, 3 and y = 100: pair0 = 2x + y, pair1 = 10x + y, nested = 3 * pair1 + 0.
TEST_F(SubgraphTest, InstancesAreExpandedWiredAndRun) {
  const auto parsed = core::load_pipeline(data_dir() / "subgraph/two_affine.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << messages(parsed.diagnostics);
  EXPECT_EQ(ids_of(parsed.doc),
            (std::vector<std::string>{"x", "y", "pair0/scale", "pair0/add", "pair1/scale", "pair1/add", "nested/zero",
                                      "nested/inner/scale", "nested/inner/add", "record"}));
  const core::NodeDecl& scale = parsed.doc.nodes[4];
  ASSERT_EQ(scale.id, "pair1/scale");
  // The substituted value is the instance's, with the instance's place; the key stays the subgraph's.
  EXPECT_EQ(scale.params.at("factor").value.as<double>(), 10);
  EXPECT_EQ(scale.params.at("factor").loc.line, 11) << "two_affine.yaml, the second for_each entry";
  EXPECT_THAT(scale.params.at("factor").loc.file, HasSubstr("two_affine.yaml"));
  EXPECT_THAT(scale.params.at("factor").key_loc.file, HasSubstr("affine.yaml"));
  EXPECT_EQ(scale.inputs.at("in").from_node, "x") << "input.x is what the instance connects";
  EXPECT_EQ(parsed.doc.nodes[3].inputs.at("a").from_node, "pair0/scale") << "inner references are prefixed";
  EXPECT_EQ(parsed.doc.nodes[7].inputs.at("in").from_node, "pair1/add") << "pair1.result is pair1/add.sum";
  EXPECT_EQ(parsed.doc.nodes[7].inputs.at("in").from_port, "sum");
  EXPECT_EQ(parsed.doc.nodes.back().inputs.at("in").from_node, "nested/inner/add");

  const core::ValidationResult v = core::validate_pipeline(parsed, registry_, without_file_checks());
  ASSERT_TRUE(v.ok()) << messages(v.diagnostics);
  const core::RunResult r = core::run_pipeline(v.pipeline, registry_, {});
  ASSERT_TRUE(r.ok) << r.failure->str();
  EXPECT_EQ(r.metrics.at("record").at("frames_count"), 3);
  EXPECT_EQ(r.metrics.at("record").at("value_sum"), 3 * ((10 + 100) + (20 + 100) + (30 + 100)));
  EXPECT_TRUE(r.metrics.count("pair0/add")) << "metrics are per instance node";

  // --set reaches an instance's node by its full id.
  const auto overridden = validate_file("subgraph/two_affine.yaml", {"pair0/scale.factor=5"});
  ASSERT_TRUE(overridden.ok()) << messages(overridden.diagnostics);
}

// The instances share the subgraph file's YAML: --set on one instance's node leaves the others'.
TEST_F(SubgraphTest, SetOnOneInstanceLeavesTheOthers) {
  const auto parsed = core::load_pipeline(data_dir() / "subgraph/two_literal.yaml", {"pair0/scale.factor=5"});
  ASSERT_FALSE(core::has_errors(parsed.diagnostics)) << messages(parsed.diagnostics);
  ASSERT_EQ(ids_of(parsed.doc), (std::vector<std::string>{"x", "pair0/scale", "pair1/scale"}));
  EXPECT_EQ(parsed.doc.nodes[1].params.at("factor").value.as<double>(), 5);
  EXPECT_EQ(parsed.doc.nodes[2].params.at("factor").value.as<double>(), 3);
}

TEST_F(SubgraphTest, WhatTheInstanceGetsWrongIsNamedWhereItIsWritten) {
  const auto parsed = core::load_pipeline(data_dir() / "subgraph/mistakes.yaml");
  const std::string all = messages(parsed.diagnostics);
  EXPECT_THAT(all, HasSubstr("mistakes.yaml:5:14: error: node 'a', key 'factr': subgraph "));
  EXPECT_THAT(all, HasSubstr("has no parameter 'factr' (parameters: factor, label); did you mean 'factor'?"));
  EXPECT_THAT(all, HasSubstr("subgraph instance 'a' must set parameter 'factor'"));
  EXPECT_THAT(all, HasSubstr("mistakes.yaml:6:26: error: node 'a', key 'z': subgraph "));
  EXPECT_THAT(all, HasSubstr("has no input 'z' (inputs: x, y)"));
  EXPECT_THAT(all, HasSubstr("input 'y' of subgraph instance 'a' ("));
  EXPECT_THAT(all, HasSubstr("mistakes.yaml:7:51: error: node 'record', key 'in': subgraph instance 'a' ("));
  EXPECT_THAT(all, HasSubstr("has no output 'reslt' (outputs: result); did you mean 'result'?"));
}

TEST_F(SubgraphTest, MistakesInsideTheSubgraphNameItsFileAndTheInstance) {
  const auto parsed = core::load_pipeline(data_dir() / "subgraph/uses_closed.yaml");
  const std::string all = messages(parsed.diagnostics);
  EXPECT_THAT(all, HasSubstr("closed.yaml:8:22: error: node 'c/scale', key 'factor': '$factr' names no parameter"));
  EXPECT_THAT(all, HasSubstr("did you mean 'factor'?"));
  EXPECT_THAT(all, HasSubstr("closed.yaml:9:18: error: node 'c/scale', key 'in': node 'scale' of subgraph "));
  EXPECT_THAT(all, HasSubstr("reads 'outside.value': a subgraph reads only its inputs ('input.<name>', declared: x)"));
  EXPECT_THAT(all, HasSubstr("subgraph loop: "));
  EXPECT_THAT(all, HasSubstr("uses_closed.yaml:5:26: error: node 'gone', key 'subgraph': cannot read subgraph"));
  EXPECT_THAT(all, Not(HasSubstr("'gone.result'"))) << "what reads a missing instance is not a second error";
  EXPECT_THAT(all, Not(HasSubstr("dangling_reference] \n")));
}

TEST_F(SubgraphTest, ASubgraphFileIsNotAPipeline) {
  const auto v = validate_file("subgraph/affine.yaml");
  EXPECT_FALSE(v.ok());
  EXPECT_THAT(messages(v.diagnostics), HasSubstr("is a subgraph file (it declares 'subgraph:'): a pipeline uses it in a node"));
}

TEST_F(SubgraphTest, ASubgraphNodeNeedsAFileAndNoStage) {
  const auto v = validate_text(
      "nodes:\n"
      "  - {id: a, stage: test.scale, subgraph: affine.yaml}\n"
      "  - {id: b, stage: test.counter, for_each: [{params: {count: 1}}]}\n");
  const std::string all = messages(v.diagnostics);
  EXPECT_THAT(all, HasSubstr("inline.yaml:2:42: error: node 'a', key 'subgraph': a node has a 'stage' or a 'subgraph', not both"));
  EXPECT_THAT(all, HasSubstr("inline.yaml:3:45: error: node 'b', key 'for_each': 'for_each' makes instances of a "
                             "subgraph: node 'b' needs 'subgraph: file.yaml' instead of its stage"));
}

// A subgraph file that extends another: its parameters added to the base's, a node appended and
// an inherited one's inputs merged. x = 1, 2, 3, y = 100: 3 * (2x) + y.
TEST_F(SubgraphTest, ASubgraphFileExtendsAnother) {
  const auto parsed = core::load_pipeline(data_dir() / "subgraph/uses_affine_twice.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << messages(parsed.diagnostics);
  EXPECT_EQ(ids_of(parsed.doc),
            (std::vector<std::string>{"x", "y", "twice/scale", "twice/add", "twice/scale2", "record"}));
  EXPECT_EQ(parsed.doc.nodes[3].inputs.at("a").from_node, "twice/scale2");
  EXPECT_EQ(parsed.doc.nodes[3].inputs.at("b").from_node, "y") << "the base's other input stays";
  const core::ValidationResult v = core::validate_pipeline(parsed, registry_, without_file_checks());
  ASSERT_TRUE(v.ok()) << messages(v.diagnostics);
  const core::RunResult r = core::run_pipeline(v.pipeline, registry_, {});
  ASSERT_TRUE(r.ok) << r.failure->str();
  EXPECT_EQ(r.metrics.at("record").at("value_sum"), 6 * (1 + 2 + 3) + 3 * 100);
}

TEST_F(SubgraphTest, SubgraphExtendsMistakesAreNamed) {
  const auto parsed = core::load_pipeline(data_dir() / "subgraph/uses_extends_mistakes.yaml");
  const std::string all = messages(parsed.diagnostics);
  EXPECT_THAT(all, HasSubstr("extends loop: "));
  EXPECT_THAT(all, HasSubstr("removes_scale.yaml:2:17: error: node 'nothing', key 'remove': 'remove' names node "
                             "'nothing', which is not inherited from a base file"));
  // The removal itself took effect: the removed node is not expanded.
  EXPECT_THAT(ids_of(parsed.doc), Not(::testing::Contains("removed/scale")));
  EXPECT_THAT(ids_of(parsed.doc), ::testing::Contains("removed/add"));
}

// for_each over a rig file's stereo pairs: one instance per pair, the pair's values in `each`.
TEST_F(SubgraphTest, ForEachOverARigsStereoPairs) {
  const auto parsed = core::load_pipeline(data_dir() / "subgraph/over_rig.yaml");
  ASSERT_TRUE(parsed.diagnostics.empty()) << messages(parsed.diagnostics);
  EXPECT_EQ(ids_of(parsed.doc),
            (std::vector<std::string>{"x", "y", "pair0/scale", "pair0/add", "pair1/scale", "pair1/add"}));
  EXPECT_EQ(parsed.doc.nodes[2].params.at("factor").value.as<double>(), 1) << "$right: camera b is index 1";
  EXPECT_EQ(parsed.doc.nodes[4].params.at("factor").value.as<double>(), 2) << "camera c is index 2";
  EXPECT_EQ(parsed.doc.nodes[2].params.at("factor").loc.line, 12) << "placed at the 'each' template";
  EXPECT_TRUE(validate_file("subgraph/over_rig.yaml").ok());
  // $calibration is the pair's file, relative to the pipeline (here: beside the rig file).
  const auto with_calibration = core::load_pipeline_string(
      "nodes:\n"
      "  - {id: x, stage: test.counter, params: {count: 1}}\n"
      "  - id: p\n"
      "    subgraph: affine.yaml\n"
      "    for_each: {rig: rig.yaml, each: {params: {factor: 1, label: $calibration}, inputs: {x: x.value, y: x.value}}}\n",
      data_dir() / "subgraph" / "inline.yaml");
  const std::string all = messages(with_calibration.diagnostics);
  EXPECT_THAT(all, HasSubstr("inline.yaml:5:37: error: node 'p1', key 'for_each': '$calibration' is not a value of rig "
                             "file"));
  EXPECT_THAT(all, HasSubstr("stereo pair 1 (values: $pair, $name, $left, $right, $left_name, $right_name; the pair "
                             "gives no calibration)"));
  EXPECT_EQ(with_calibration.doc.nodes.size(), 1u) << "no instance is made when one pair is refused";
}

TEST_F(SubgraphTest, RigMistakesAreNamedInTheRigFile) {
  auto over = [&](const std::string& rig) {
    return messages(core::load_pipeline_string(
                        "nodes:\n"
                        "  - {id: x, stage: test.counter, params: {count: 1}}\n"
                        "  - id: p\n"
                        "    subgraph: affine.yaml\n"
                        "    for_each: {rig: " + rig + ", each: {params: {factor: 1}, inputs: {x: x.value, y: x.value}}}\n",
                        data_dir() / "subgraph" / "inline.yaml")
                        .diagnostics);
  };
  const std::string bad = over("bad_rig.yaml");
  EXPECT_THAT(bad, HasSubstr("bad_rig.yaml:6:14: error: node 'p', key 'for_each': rig file "));
  EXPECT_THAT(bad, HasSubstr("names camera 'a' twice"));
  EXPECT_THAT(bad, HasSubstr("bad_rig.yaml:9:24: error: node 'p', key 'for_each': stereo pair 0 of rig file"));
  EXPECT_THAT(bad, HasSubstr("'right' names no camera of the rig ('bb'); did you mean b?"));
  EXPECT_THAT(bad, HasSubstr("bad_rig.yaml:10:7: error: node 'p', key 'for_each': stereo pair 1 of rig file"));
  EXPECT_THAT(bad, HasSubstr("uses camera 'b' as both left and right"));
  EXPECT_THAT(over("absent.yaml"), HasSubstr("inline.yaml:5:21: error: node 'p', key 'for_each': cannot read rig file"));
  EXPECT_THAT(over("affine.yaml"), HasSubstr("is not a rig file with stereo pairs"));
  EXPECT_THAT(bad, Not(HasSubstr("must set parameter"))) << "no instance made, so no second error";
}

}  // namespace
}  // namespace visionpipe::test

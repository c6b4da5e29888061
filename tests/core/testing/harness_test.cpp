// The one-stage test harness: building a stage from YAML, parameter errors, pushing inputs,
// reading outputs, the lifecycle, and errors from the stage.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <visionpipe/testing/harness.hpp>
#include <visionpipe/visionpipe.hpp>

#include "test_number.hpp"

namespace {

namespace fs = std::filesystem;
using visionpipe::Error;
using visionpipe::Image;
using visionpipe::Packet;
using visionpipe::testing::HarnessOptions;
using visionpipe::testing::StageHarness;
using visionpipe_test::TestNumber;

// The real plugins and the test plugin.
HarnessOptions with_test_plugin() {
  HarnessOptions o;
  o.plugin_dirs = {VISIONPIPE_PLUGIN_DIR, VISIONPIPE_TEST_PLUGIN_DIR};
  return o;
}

// The message of the visionpipe::Error that `f` throws ("" and a test failure when none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-visionpipe exception: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << "'" << (part) << "' not in:\n" << (text)

TEST(StageHarness, PassthroughForwardsTheSamePacketWithTheDefaultPluginPath) {
  auto h = StageHarness::from_yaml("stage: util.passthrough\nparams: {}\n");
  const auto image = std::make_shared<const Image>(Image{cv::Mat(4, 6, CV_8UC1, cv::Scalar(9)), "left"});
  for (int frame = 0; frame < 2; ++frame) {
    h.push("image", Packet::share(image));
    ASSERT_TRUE(h.run_frame());
  }
  const auto& out = h.outputs("image");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].payload_address(), image.get());
  EXPECT_EQ(out[1].as<Image>()->mat.data, image->mat.data);
  EXPECT_EQ(out[0].frame_index(), 0u);
  EXPECT_EQ(out[1].frame_index(), 1u);
  EXPECT_EQ(h.outputs_as<Image>("image")[1]->camera, "left");
  EXPECT_EQ(h.frames_run(), 2u);
}

TEST(StageHarness, SourceRunsUntilEndOfStreamWithItsOwnPacketType) {
  auto h = StageHarness::from_yaml(R"(
stage: test.counter
params: {count: 3, start: 10, step: 5}
)", with_test_plugin());
  EXPECT_TRUE(h.run_frame());
  EXPECT_TRUE(h.run_frame());
  EXPECT_TRUE(h.run_frame());
  EXPECT_FALSE(h.run_frame());
  EXPECT_FALSE(h.run_frame());  // stays ended; process() is not called again
  const auto& out = h.outputs("value");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].type(), "test.number");
  const auto values = h.outputs_as<TestNumber>("value");
  EXPECT_EQ(values[0]->value, 10);
  EXPECT_EQ(values[2]->value, 20);
  EXPECT_EQ(out[2].timestamp_ns(), 2'000'000);  // timestamp_step_ms = 1
  EXPECT_EQ(h.frames_run(), 3u);
  h.close();
  EXPECT_EQ(h.metrics().values.at("process_calls"), 4);
}

TEST(StageHarness, TwoInputsOfOneFrame) {
  auto h = StageHarness::from_yaml("stage: test.add", with_test_plugin());
  h.push("a", TestNumber{2});
  h.push("b", TestNumber{3.5});
  ASSERT_TRUE(h.run_frame());
  EXPECT_EQ(h.outputs_as<TestNumber>("sum").at(0)->value, 5.5);
}

TEST(StageHarness, StageStateCarriesAcrossFrames) {
  auto h = StageHarness::from_yaml("stage: test.scale\nparams: {factor: 10, accumulate: true}", with_test_plugin());
  for (double v : {1.0, 2.0, 3.0}) {
    h.push("in", TestNumber{v});
    ASSERT_TRUE(h.run_frame());
  }
  const auto out = h.outputs_as<TestNumber>("out");
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0]->value, 10);
  EXPECT_EQ(out[1]->value, 30);
  EXPECT_EQ(out[2]->value, 60);
}

TEST(StageHarness, LifecycleOpenOnFirstFrameMetricsAfterClose) {
  auto h = StageHarness::from_yaml("stage: test.sleep\nparams: {ms: 0}", with_test_plugin());
  h.push("in", TestNumber{1});
  ASSERT_TRUE(h.run_frame());
  EXPECT_CONTAINS(error_of([&] { h.metrics(); }), "after close()");
  h.close();
  h.close();  // once only
  const auto m = h.metrics();
  EXPECT_EQ(m.values.at("open_calls"), 1);
  EXPECT_EQ(m.values.at("process_calls"), 1);
  EXPECT_EQ(m.values.at("close_calls"), 1);
  EXPECT_CONTAINS(error_of([&] { h.run_frame(); }), "after close()");
}

TEST(StageHarness, OutputPathsResolveAgainstTheOutputFolder) {
  const fs::path out = fs::temp_directory_path() / ("vp_harness_test_" + std::to_string(::getpid()));
  fs::remove_all(out);
  HarnessOptions options = with_test_plugin();
  options.output_dir = out;
  {
    auto h = StageHarness::from_yaml("stage: test.record\nparams: {write_file: true, file: sub/rec.txt}", options);
    h.push("in", TestNumber{4.5});
    ASSERT_TRUE(h.run_frame());
    h.close();
  }
  std::ifstream in(out / "sub" / "rec.txt");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "0 4.5");
  fs::remove_all(out);
}

// --- parameter errors: all listed in one visionpipe::Error -----------------------------------

TEST(StageHarness, EveryParameterProblemIsListed) {
  const std::string message = error_of([] {
    StageHarness::from_yaml(R"(
stage: test.counter
params:
  cout: 3
  start: abc
  sleep_ms: -1
)", with_test_plugin());
  });
  EXPECT_CONTAINS(message, "3 problems");
  EXPECT_CONTAINS(message, "key 'cout'");
  EXPECT_CONTAINS(message, "did you mean count?");
  EXPECT_CONTAINS(message, "key 'start'");
  EXPECT_CONTAINS(message, "abc");
  EXPECT_CONTAINS(message, "key 'sleep_ms'");
  EXPECT_CONTAINS(message, "harness YAML:4:");  // cout's line in the snippet, as `validate` prints it
  EXPECT_CONTAINS(message, "[unknown_key]");    // the validator's diagnostic kinds
}

TEST(StageHarness, MissingRequiredParameter) {
  const std::string message = error_of([] { StageHarness::from_yaml("stage: test.params", with_test_plugin()); });
  EXPECT_CONTAINS(message, "key 'label'");
  EXPECT_CONTAINS(message, "required");
}

TEST(StageHarness, CrossParameterCheck) {
  const std::string message = error_of([] {
    StageHarness::from_yaml("stage: test.params\nparams: {label: x, low: 50, high: 10}", with_test_plugin());
  });
  EXPECT_CONTAINS(message, "key 'low'");
  EXPECT_CONTAINS(message, "low (50) must not exceed high (10)");
}

TEST(StageHarness, RangeAndChoices) {
  const std::string message = error_of([] {
    StageHarness::from_yaml("stage: test.params\nparams: {label: x, high: 101, mode: slow}", with_test_plugin());
  });
  EXPECT_CONTAINS(message, "key 'high'");
  EXPECT_CONTAINS(message, "101");
  EXPECT_CONTAINS(message, "key 'mode'");
  EXPECT_CONTAINS(message, "fast");
}

TEST(StageHarness, ValidParametersReachTheStage) {
  auto h = StageHarness::from_yaml("stage: test.params\nparams: {label: x, low: 3, high: 7}", with_test_plugin());
  h.close();
  EXPECT_EQ(h.metrics().values.at("low"), 3);
  EXPECT_EQ(h.metrics().values.at("high"), 7);
}

TEST(StageHarness, UnknownStageSuggestsTheNearestName) {
  const std::string message = error_of([] { StageHarness::from_yaml("stage: util.passtrough", with_test_plugin()); });
  EXPECT_CONTAINS(message, "unknown stage 'util.passtrough'");
  EXPECT_CONTAINS(message, "did you mean util.passthrough?");
}

TEST(StageHarness, BadYamlNamesTheLine) {
  EXPECT_CONTAINS(error_of([] { StageHarness::from_yaml("stage: test.add\nparams: {a: [1, 2\n"); }), "line");
  EXPECT_CONTAINS(error_of([] { StageHarness::from_yaml("params: {}"); }), "'stage' must name a stage");
  EXPECT_CONTAINS(error_of([] { StageHarness::from_yaml("stage: test.add\nparms: {}", with_test_plugin()); }),
                  "did you mean params?");
}

TEST(StageHarness, MissingPluginFolderIsReported) {
  HarnessOptions options;
  options.plugin_dirs = {"/nonexistent/visionpipe/plugins"};
  const std::string message = error_of([&] { StageHarness::from_yaml("stage: util.passthrough", options); });
  EXPECT_CONTAINS(message, "/nonexistent/visionpipe/plugins");
  EXPECT_CONTAINS(message, "does not exist");
}

// --- inputs and outputs -------------------------------------------------------------------------

TEST(StageHarness, PushChecksPortAndType) {
  auto h = StageHarness::from_yaml("stage: test.add", with_test_plugin());
  EXPECT_CONTAINS(error_of([&] { h.push("aa", TestNumber{1}); }), "did you mean a?");
  const std::string wrong = error_of([&] { h.push("a", Image{cv::Mat(2, 2, CV_8UC1), ""}); });
  EXPECT_CONTAINS(wrong, "takes 'test.number' packets, got 'image'");
  EXPECT_CONTAINS(error_of([&] { h.outputs("summ"); }), "did you mean sum?");
}

TEST(StageHarness, MissingRequiredInputIsAMistakeOfTheTest) {
  auto h = StageHarness::from_yaml("stage: test.add", with_test_plugin());
  h.push("a", TestNumber{1});
  EXPECT_CONTAINS(error_of([&] { h.run_frame(); }), "input 'b' is required");
}

TEST(StageHarness, StageErrorsPropagateWithTheFrame) {
  auto h = StageHarness::from_yaml("stage: test.fail\nparams: {at_frame: 1, error: std}", with_test_plugin());
  h.push("in", TestNumber{1});
  ASSERT_TRUE(h.run_frame());
  h.push("in", TestNumber{2});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_CONTAINS(message, "planned failure at frame 1");
  EXPECT_CONTAINS(message, "at frame 1");
  EXPECT_EQ(h.outputs("out").size(), 1u);  // the failed frame emitted nothing
}

TEST(StageHarness, OpenErrorsPropagate) {
  auto h = StageHarness::from_yaml("stage: test.fail\nparams: {in_open: true}", with_test_plugin());
  h.push("in", TestNumber{1});
  EXPECT_CONTAINS(error_of([&] { h.run_frame(); }), "planned failure in open");
}

// --- one error path: what the executor reports, whatever the stage threw -----------------------

struct HarnessFailureCase {
  const char* phase;
  const char* parameter;
  const char* error;
  const char* expected;  // the stage's message as the user reads it
};

class HarnessFailureTest : public ::testing::TestWithParam<HarnessFailureCase> {};

TEST_P(HarnessFailureTest, EveryKindOfExceptionInEveryPhaseGivesTheExecutorsMessage) {
  const HarnessFailureCase& c = GetParam();
  const std::string yaml = "stage: test.fail\nid: boom\nparams: {" + std::string(c.parameter) +
                           ": " + (std::string(c.parameter) == "at_frame" ? "0" : "true") + ", error: " + c.error + "}";
  const std::string message = error_of([&] {
    auto h = StageHarness::from_yaml(yaml, with_test_plugin());
    h.push("in", TestNumber{1});
    h.run_frame();
    h.close();
    h.metrics();
  });
  std::string head = "node 'boom' (stage test.fail, plugin test) failed in " + std::string(c.phase);
  if (std::string(c.phase) == "process") head += " at frame 0";
  EXPECT_EQ(message.rfind(head + ": ", 0), 0u) << message;
  EXPECT_CONTAINS(message, c.expected);
  EXPECT_EQ(message.find("OpenCV("), std::string::npos) << "OpenCV's banner leaked: " << message;
}

INSTANTIATE_TEST_SUITE_P(
    PhasesAndErrorKinds, HarnessFailureTest,
    ::testing::Values(HarnessFailureCase{"construct", "in_construct", "invalid_argument", "planned failure in construct"},
                      HarnessFailureCase{"construct", "in_construct", "visionpipe", "planned failure in construct"},
                      HarnessFailureCase{"open", "in_open", "cv", "check failed: planned failure in open"},
                      HarnessFailureCase{"process", "at_frame", "bad_alloc", "out of memory (std::bad_alloc)"},
                      HarnessFailureCase{"process", "at_frame", "cv", "check failed: planned failure at frame 0"},
                      HarnessFailureCase{"process", "at_frame", "other", "unknown exception"},
                      HarnessFailureCase{"close", "in_close", "std", "planned failure in close"},
                      HarnessFailureCase{"metrics", "in_metrics", "invalid_argument", "planned failure in metrics"}),
    [](const auto& info) { return std::string(info.param.phase) + "_" + info.param.error; });

TEST(StageHarness, CvExceptionDetailIsTheSourceLocation) {
  auto h = StageHarness::from_yaml("stage: test.fail\nparams: {at_frame: 0, error: cv}", with_test_plugin());
  h.push("in", TestNumber{1});
  try {
    h.run_frame();
    ADD_FAILURE() << "did not throw";
  } catch (const Error& e) {
    EXPECT_CONTAINS(e.detail(), "test_stages.cpp:");
  }
}

TEST(StageHarness, AnUndeclaredMetricIsAFailureOfTheStage) {
  auto h = StageHarness::from_yaml("stage: test.fail\nparams: {undeclared_metric: true}", with_test_plugin());
  h.push("in", TestNumber{1});
  ASSERT_TRUE(h.run_frame());
  h.close();
  const std::string message = error_of([&] { h.metrics(); });
  EXPECT_CONTAINS(message, "failed in metrics");
  EXPECT_CONTAINS(message, "stage test.fail (node 'test.fail')");
  EXPECT_CONTAINS(message, "'undeclared_value'");
  EXPECT_CONTAINS(message, "does not declare");
}

TEST(StageHarness, ParameterWarningsAreTheValidatorsDiagnostics) {
  // test.params has no warn check; a real one: stereo.sgbm's working-range check.
  auto h = StageHarness::from_yaml(
      "stage: stereo.sgbm\nparams: {num_disparities: 16, working_distance_m: 0.2, baseline_m: 0.1, "
      "horizontal_fov_deg: 90, image_width_px: 640}\n",
      with_test_plugin());
  ASSERT_EQ(h.parameter_warnings().size(), 1u);
  EXPECT_CONTAINS(h.parameter_warnings()[0], "harness YAML:");
  EXPECT_CONTAINS(h.parameter_warnings()[0], "warning: node 'stereo.sgbm', key 'num_disparities'");
  EXPECT_CONTAINS(h.parameter_warnings()[0], "[param_warning]");
}

}  // namespace

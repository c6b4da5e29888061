// Runtime profiles in a run: a pressure reading crosses its threshold mid-run with noise; the
// selector's hysteresis decides, the reading of frame N chooses the profile of frames N + 1 on,
// and test.scale's factor (reconfigurable) changes exactly there, whatever the thread count.
//
// The readings come from their own slow source (test.readings, 1 ms per call) while test.scale
// reads test.counter: without the ordering the executor adds, the scale branch would run ahead
// of the readings that decide its profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/pipeline.hpp"
#include "visionpipe/core/registry.hpp"
#include "visionpipe/core/validate.hpp"

namespace visionpipe::test {
namespace {

namespace fs = std::filesystem;

constexpr double kThreshold = 1.02;
constexpr int kFrames = 120;
constexpr double kLandFactor = 1.0;
constexpr double kUnderwaterFactor = 10.0;

// 0.98 bar up to 1.06 bar over frames 0..59, down to 0.96 bar over 60..119, plus uniform noise of +-0.01
// bar from a fixed linear congruential sequence: around the threshold readings fall on both sides.
std::vector<double> noisy_crossing() {
  std::vector<double> values;
  std::uint32_t state = 12345;
  for (int k = 0; k < kFrames; ++k) {
    const double level = k < 60 ? 0.98 + 0.08 * k / 59.0 : 1.06 - 0.10 * (k - 60) / 59.0;
    state = state * 1664525u + 1013904223u;
    const double noise = 0.01 * (2.0 * (state >> 8) / 16777216.0 - 1.0);
    values.push_back(level + noise);
  }
  return values;
}

// What the README specifies, written out independently of the executor: per frame, whether the
// profile in effect is `underwater`; and the frames whose reading switched.
struct Expected {
  std::vector<bool> underwater;  // per frame
  std::vector<std::uint64_t> switch_frames;
};
Expected expected_profiles(const std::vector<double>& readings, double hysteresis) {
  Expected e;
  bool state = false;  // default: land
  for (size_t k = 0; k < readings.size(); ++k) {
    e.underwater.push_back(state);  // decided by the readings before frame k
    bool next = state;
    if (readings[k] > kThreshold) next = true;
    else if (readings[k] < kThreshold - hysteresis) next = false;
    if (next != state) e.switch_frames.push_back(k);
    state = next;
  }
  return e;
}

std::string list(const std::vector<double>& values) {
  std::ostringstream os;
  os.precision(17);
  os << '[';
  for (size_t i = 0; i < values.size(); ++i) os << (i ? ", " : "") << values[i];
  os << ']';
  return os.str();
}

std::string pipeline_yaml(const std::vector<double>& readings, double hysteresis) {
  std::ostringstream os;
  os << "nodes:\n"
        "  - id: pressure\n"
        "    stage: test.readings\n"
        "    params: {sleep_ms: 1, values: " << list(readings) << "}\n"
        "  - id: numbers\n"
        "    stage: test.counter\n"
        "    params: {count: " << kFrames << ", start: 1}\n"
        "  - id: scale\n"
        "    stage: test.scale\n"
        "    params: {factor: " << kLandFactor << "}\n"
        "    inputs: {in: numbers.value}\n"
        "  - id: record\n"
        "    stage: test.record\n"
        "    params: {write_file: true, file: scaled.txt}\n"
        "    inputs: {in: scale.out}\n"
        "profiles:\n"
        "  default: land\n"
        "  select: {from: pressure.value, threshold: " << kThreshold << ", hysteresis: " << hysteresis
     << ", above: underwater, below: land}\n"
        "  land: {}\n"
        "  underwater: {scale.factor: " << kUnderwaterFactor << "}\n";
  return os.str();
}

struct Outcome {
  core::RunResult result;
  std::vector<double> factors;  // per frame: the factor test.scale applied
};

class ProfilesRunTest : public ::testing::Test {
 protected:
  ProfilesRunTest() { registry_.load_file(fs::path(VISIONPIPE_TEST_PLUGIN_DIR) / "visionpipe-test.so"); }

  Outcome run(const std::vector<double>& readings, double hysteresis, int threads) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    const fs::path dir = fs::path(VISIONPIPE_BINARY_DIR) / "tests" / "profiles-scratch" /
                         (std::string(info->name()) + "-h" + std::to_string(hysteresis) + "-t" + std::to_string(threads));
    fs::remove_all(dir);
    fs::create_directories(dir);
    core::ValidateOptions vo;
    vo.output_dir = dir;
    const auto validated =
        core::validate_pipeline(core::load_pipeline_string(pipeline_yaml(readings, hysteresis), dir / "profiles.yaml"),
                                registry_, vo);
    EXPECT_TRUE(validated.ok()) << core::format_diagnostics(validated.diagnostics);
    core::RunOptions options;
    options.threads = threads;
    options.output_dir = dir;
    Outcome out;
    out.result = core::run_pipeline(validated.pipeline, registry_, options);
    core::write_run_reports(out.result, dir);
    std::ifstream in(dir / "scaled.txt");
    std::uint64_t frame = 0;
    double value = 0;
    while (in >> frame >> value) {
      EXPECT_EQ(frame, out.factors.size());
      out.factors.push_back(value / static_cast<double>(frame + 1));  // the counter gives frame + 1
    }
    const auto timing = nlohmann::json::parse(std::ifstream(dir / "timing.json"));
    EXPECT_EQ(timing.at("profile_switch_count").get<size_t>(), out.result.profile_switches.size());
    EXPECT_EQ(timing.at("initial_profile"), "land");
    return out;
  }

  core::Registry registry_;
};

TEST_F(ProfilesRunTest, HysteresisSwitchesOnceEachWayAndTheFactorChangesTheFrameAfterTheReading) {
  const std::vector<double> readings = noisy_crossing();
  const double hysteresis = 0.03;  // more than the noise's 0.02 peak to peak
  const Expected expected = expected_profiles(readings, hysteresis);
  ASSERT_EQ(expected.switch_frames.size(), 2u) << "the test signal must cross up once and down once";
  for (int threads : {1, 2, 4}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const Outcome out = run(readings, hysteresis, threads);
    ASSERT_TRUE(out.result.ok) << (out.result.failure ? out.result.failure->str() : "");
    ASSERT_EQ(out.result.profile_switches.size(), 2u);
    EXPECT_EQ(out.result.profile_switches[0].frame, expected.switch_frames[0]);
    EXPECT_EQ(out.result.profile_switches[0].from, "land");
    EXPECT_EQ(out.result.profile_switches[0].to, "underwater");
    EXPECT_GT(out.result.profile_switches[0].reading, kThreshold);
    EXPECT_EQ(out.result.profile_switches[1].frame, expected.switch_frames[1]);
    EXPECT_EQ(out.result.profile_switches[1].to, "land");
    EXPECT_LT(out.result.profile_switches[1].reading, kThreshold - hysteresis);
    ASSERT_EQ(out.factors.size(), static_cast<size_t>(kFrames));
    for (int k = 0; k < kFrames; ++k)
      EXPECT_DOUBLE_EQ(out.factors[k], expected.underwater[k] ? kUnderwaterFactor : kLandFactor) << "frame " << k;
    // The stage was handed new values once per switch, not once per frame.
    EXPECT_EQ(out.result.metrics.at("scale").at("reconfigure_calls"), 2);
  }
}

TEST_F(ProfilesRunTest, WithoutHysteresisTheSameNoiseFlapsAndEveryFlapIsApplied) {
  const std::vector<double> readings = noisy_crossing();
  const Expected expected = expected_profiles(readings, 0.0);
  ASSERT_GT(expected.switch_frames.size(), 4u) << "the noise must make a bare threshold flap";
  std::vector<std::uint64_t> first_run;
  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const Outcome out = run(readings, 0.0, threads);
    ASSERT_TRUE(out.result.ok) << (out.result.failure ? out.result.failure->str() : "");
    std::vector<std::uint64_t> frames;
    for (const auto& s : out.result.profile_switches) frames.push_back(s.frame);
    EXPECT_EQ(frames, expected.switch_frames);
    ASSERT_EQ(out.factors.size(), static_cast<size_t>(kFrames));
    for (int k = 0; k < kFrames; ++k)
      EXPECT_DOUBLE_EQ(out.factors[k], expected.underwater[k] ? kUnderwaterFactor : kLandFactor) << "frame " << k;
    if (first_run.empty()) first_run = frames;
    else EXPECT_EQ(frames, first_run) << "the switch frames depend on the thread count";
  }
}

TEST_F(ProfilesRunTest, SetProfilesDefaultStartsInAnotherProfileAndNoSelectorMeansNoSwitch) {
  std::string yaml = pipeline_yaml(std::vector<double>(10, 1.5), 0.0);
  yaml.erase(yaml.find("  select:"), yaml.find("  land:") - yaml.find("  select:"));
  const fs::path dir = fs::path(VISIONPIPE_BINARY_DIR) / "tests" / "profiles-scratch" / "no-selector";
  fs::create_directories(dir);
  core::ValidateOptions vo;
  vo.output_dir = dir;
  const auto validated = core::validate_pipeline(
      core::load_pipeline_string(yaml, dir / "profiles.yaml", {"profiles.default=underwater"}), registry_, vo);
  ASSERT_TRUE(validated.ok()) << core::format_diagnostics(validated.diagnostics);
  core::RunOptions options;
  options.threads = 2;
  options.output_dir = dir;
  const core::RunResult result = core::run_pipeline(validated.pipeline, registry_, options);
  ASSERT_TRUE(result.ok) << (result.failure ? result.failure->str() : "");
  EXPECT_EQ(result.initial_profile, "underwater");
  EXPECT_TRUE(result.profile_switches.empty());
  EXPECT_EQ(result.metrics.at("scale").at("reconfigure_calls"), 0);
  // Started with the underwater values: 10 * (1 + 2 + ... + kFrames).
  EXPECT_EQ(result.metrics.at("record").at("value_sum"), kUnderwaterFactor * kFrames * (kFrames + 1) / 2);
}

// A selector whose source gives no reading at all (a sensor that is not there): the run goes on in
// the default profile and says so, rather than looking like a run that stayed on land. The
// warning is not given when readings came.
TEST_F(ProfilesRunTest, ASelectorThatNeverReadsIsAWarning) {
  const Outcome silent = run({}, 0.0, 2);
  ASSERT_TRUE(silent.result.ok) << (silent.result.failure ? silent.result.failure->str() : "");
  EXPECT_TRUE(silent.result.profile_switches.empty());
  ASSERT_EQ(silent.result.stream_warnings.size(), 1u);
  EXPECT_EQ(silent.result.stream_warnings[0],
            "profiles: the selector 'pressure.value' gave no reading this run: profile 'land' stayed in effect by "
            "default, not by a reading");
  const Outcome heard = run(std::vector<double>(kFrames, 1.0), 0.0, 2);
  EXPECT_TRUE(heard.result.stream_warnings.empty());
}

}  // namespace
}  // namespace visionpipe::test

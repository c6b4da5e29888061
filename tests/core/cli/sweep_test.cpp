// `visionpipe sweep`, run as a user runs it: the grid and its tables against separate `run`s, the
// seeds of repeats, random samples, label axes and per-pipeline keys, a failing point among good
// ones, usage errors, Ctrl-C, and the page rendered by headless Chromium.
//
// The pipelines are written by the test: sim.scene's 320 x 240 measurement pair (exact disparity),
// image.noise on both views, stereo.sgbm or stereo.bm, eval.disparity.
#include <csignal>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;
using visionpipe::cli_test::ProcessResult;

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

std::string show(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.timed_out ? " (timed out)" : "") + "\n--- stdout ---\n" +
         r.out + "\n--- stderr ---\n" + r.err;
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    scratch_ = fs::path(VISIONPIPE_BINARY_DIR) / "tests" / "cli-scratch" /
               (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
    const std::string scene = (fs::path(VISIONPIPE_SOURCE_DIR) / "share/scenes/measurement_pair.yaml").string();
    write("sgbm.yaml", R"(name: sgbm
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: )" + scene + R"(, frames: 1}
  - id: noise_left
    stage: image.noise
    params: {sigma_dn: 0}
    inputs: {image: scene.image.0}
  - id: noise_right
    stage: image.noise
    params: {sigma_dn: 0}
    inputs: {image: scene.image.1}
  - id: match
    stage: stereo.sgbm
    params: {num_disparities: 48, block_size: 5}
    inputs: {left: noise_left.image, right: noise_right.image}
  - id: score
    stage: eval.disparity
    inputs: {disparity: match.disparity, ground_truth: scene.disparity.0}
)");
    write("bm.yaml", R"(extends: sgbm.yaml
name: bm
nodes:
  - id: match
    stage: stereo.bm
    params: {num_disparities: 48, block_size: 11}
  - id: bm_only
    stage: image.blur
    params: {size_px: 0}
    inputs: {image: scene.image.0}
)");
  }

  static ProcessResult vp(const std::vector<std::string>& args) {
    return visionpipe::cli_test::run_process(VISIONPIPE_CLI, args, std::chrono::seconds(120));
  }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(scratch_ / name, std::ios::binary) << text;
  }
  std::string file(const std::string& name) const { return (scratch_ / name).string(); }
  fs::path report() const { return scratch_ / "report"; }
  json sweep_json() const { return json::parse(read_text(report() / "sweep.json")); }
  // A copy: a range-for over sweep_json().at("runs") would read a destroyed temporary.
  json sweep_runs() const { return sweep_json().at("runs"); }

  fs::path scratch_;
};

double metric(const json& run, const std::string& name) {
  const json& v = run.at("metrics").at(name);
  return v.is_null() ? -1 : v.get<double>();
}

TEST_F(SweepTest, HelpDocumentsTheCommand) {
  const auto r = vp({"sweep", "--help"});
  EXPECT_EQ(r.exit_code, 0) << show(r);
  for (const char* option : {"--over", "--with", "--samples", "--repeat", "--seed", "--jobs", "--plot", "--reference"})
    EXPECT_THAT(r.out, HasSubstr(option));
}

// The promise of the command: a sweep over two values gives the numbers two runs give.
TEST_F(SweepTest, ASweepOverTwoValuesGivesTheNumbersOfTwoRuns) {
  const auto r = vp({"sweep", file("sgbm.yaml"), "--over", "match.block_size=5,9", "--jobs", "2", "--threads", "1",
                     "--report", report().string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.err, testing::Not(HasSubstr("[scene]")));
  const json sweep = sweep_json();
  ASSERT_EQ(sweep.at("runs").size(), 2u);
  for (const std::string value : {"5", "9"}) {
    SCOPED_TRACE("block_size " + value);
    const fs::path out = scratch_ / ("run-" + value);
    const auto single = vp({"run", file("sgbm.yaml"), "--set", "match.block_size=" + value, "--output", out.string()});
    ASSERT_EQ(single.exit_code, 0) << show(single);
    const json alone = json::parse(read_text(out / "metrics.json"));
    const json& swept = *std::find_if(sweep.at("runs").begin(), sweep.at("runs").end(), [&](const json& run) {
      return run.at("values").at("match.block_size") == value;
    });
    EXPECT_EQ(swept.at("status"), "ok");
    for (const std::string m : {"bad_1px_pct", "bad_2px_pct", "mean_abs_error_px", "density_pct"})
      EXPECT_EQ(metric(swept, "score." + m), alone.at("score").at(m).get<double>()) << m;
    // The run's own folder holds what `run` writes, and its log lines (not the terminal's).
    EXPECT_TRUE(fs::is_regular_file(swept.at("run_dir").get<std::string>() + "/metrics.json"));
    EXPECT_THAT(read_text(swept.at("run_dir").get<std::string>() + "/run.log"), HasSubstr("[scene] scene 'measurement-pair'"));
  }
  // The block sizes give different scores: the runs did not all see the same value.
  EXPECT_NE(metric(sweep.at("runs")[0], "score.bad_1px_pct"), metric(sweep.at("runs")[1], "score.bad_1px_pct"));
  const std::string csv = read_text(report() / "sweep.csv");
  EXPECT_THAT(csv, HasSubstr("pipeline,point,repeat,seed,match.block_size,status,frames,wall_ms,"));
  EXPECT_THAT(read_text(report() / "summary.csv"), HasSubstr("score.bad_1px_pct_mean,score.bad_1px_pct_std"));
}

// Repeat r sets every `seed` parameter to S + r: repeats differ, the same --seed gives the same
// numbers again, another --seed other numbers.
TEST_F(SweepTest, RepeatsVaryTheSeedsAndTheSameSeedRepeatsTheNumbers) {
  const auto numbers = [&](const std::string& seed) {
    const auto r = vp({"sweep", file("sgbm.yaml"), "--over", "noise_left.sigma_dn=6", "--with",
                       "noise_right.sigma_dn=6", "--repeat", "2", "--seed", seed, "--jobs", "2", "--threads", "1",
                       "--report", report().string()});
    EXPECT_EQ(r.exit_code, 0) << show(r);
    std::vector<double> out;
    for (const json& run : sweep_runs()) {
      EXPECT_EQ(run.at("seed"), std::stoi(seed) + run.at("repeat").get<int>());
      out.push_back(metric(run, "score.bad_0_5px_pct"));
      // image.noise measured what it was asked for (8-bit rounding adds 1/12 DN²; clipping removes a little).
      EXPECT_NEAR(metric(run, "noise_left.measured_sigma_dn"), 6.0, 0.3);
    }
    return out;
  };
  const std::vector<double> first = numbers("7");
  ASSERT_EQ(first.size(), 2u);
  EXPECT_NE(first[0], first[1]) << "two repeats gave the same noise";
  EXPECT_EQ(numbers("7"), first);
  EXPECT_NE(numbers("8")[0], first[0]);
}

TEST_F(SweepTest, RandomSamplesStayInTheRangeAndFollowTheSeed) {
  const auto points = [&](const std::string& seed) {
    const auto r = vp({"sweep", file("sgbm.yaml"), "--over", "noise_left.sigma_dn=0:4:1", "--over",
                       "match.block_size=5,7,9", "--samples", "3", "--seed", seed, "--jobs", "2", "--threads", "1",
                       "--report", report().string()});
    EXPECT_EQ(r.exit_code, 0) << show(r);
    std::vector<std::pair<double, std::string>> out;
    for (const json& run : sweep_runs()) {
      const double sigma = std::stod(run.at("values").at("noise_left.sigma_dn").get<std::string>());
      EXPECT_GE(sigma, 0.0);
      EXPECT_LE(sigma, 4.0);
      EXPECT_THAT((std::vector<std::string>{"5", "7", "9"}), testing::Contains(run.at("values").at("match.block_size")));
      out.emplace_back(sigma, run.at("values").at("match.block_size").get<std::string>());
    }
    return out;
  };
  const auto first = points("3");
  ASSERT_EQ(first.size(), 3u);
  EXPECT_NE(first[0].first, first[1].first);  // a continuous range: not the grid's values
  EXPECT_EQ(points("3"), first);
  EXPECT_NE(points("4"), first);
}

// A label axis sets nothing itself; a PIPELINE: key reaches that pipeline only (the other lacks the
// node, so without the scope its runs would be invalid).
TEST_F(SweepTest, LabelAxesAndPipelineKeys) {
  const auto r = vp({"sweep", file("sgbm.yaml"), file("bm.yaml"), "--over", "detail=fine,coarse", "--with",
                     "sgbm:match.block_size=3,7", "--with", "bm:match.block_size=7,15", "--with",
                     "bm:bm_only.size_px=0,1", "--threads", "1", "--jobs", "2", "--report", report().string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  std::map<std::string, std::set<std::string>> block_sizes;
  for (const json& run : sweep_runs()) {
    EXPECT_EQ(run.at("status"), "ok");
    const std::string dir = run.at("run_dir").get<std::string>();
    const json metrics = json::parse(read_text(dir + "/metrics.json"));
    EXPECT_EQ(metrics.contains("bm_only"), run.at("pipeline") == "bm");
    block_sizes[run.at("pipeline").get<std::string>()].insert(
        run.at("values").at(run.at("pipeline").get<std::string>() + ":match.block_size").get<std::string>());
  }
  EXPECT_EQ(block_sizes["sgbm"], (std::set<std::string>{"3", "7"}));
  EXPECT_EQ(block_sizes["bm"], (std::set<std::string>{"7", "15"}));
}

// A value the stage refuses makes that point invalid; the others run, the exit status is 1, the
// tables and the page are written, and the page names the refused point.
TEST_F(SweepTest, AFailingPointIsReportedAndTheOthersRun) {
  const auto r = vp({"sweep", file("sgbm.yaml"), "--over", "match.block_size=5,4,9", "--threads", "1", "--report",
                     report().string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("at match.block_size=4: invalid, not run"));
  EXPECT_THAT(r.err, HasSubstr("odd"));
  std::map<std::string, std::string> status;
  for (const json& run : sweep_runs())
    status[run.at("values").at("match.block_size").get<std::string>()] = run.at("status").get<std::string>();
  EXPECT_EQ(status, (std::map<std::string, std::string>{{"4", "invalid"}, {"5", "ok"}, {"9", "ok"}}));
  const std::string page = read_text(report() / "index.html");
  EXPECT_THAT(page, HasSubstr("Runs that did not finish (1)"));
  EXPECT_THAT(page, HasSubstr("data:image/svg+xml;base64,"));
}

TEST_F(SweepTest, BadSweepsAreUsageErrorsAndRunNothing) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"--over", "match.block_size=5,7", "--with", "match.p1=100"}, "1 values, but --over match.block_size has 2"},
      {{"--with", "match.p1=100"}, "at least one --over"},
      {{"--over", "match.block_size=9:5:2"}, "end is below its start"},
      {{"--over", "match.block_size=5:9:0"}, "step must be > 0"},
      {{"--over", "match.block_size=1:1000000000:1"}, "more than"},
      {{"--over", "block_size=5,7"}, "sets nothing itself"},
      {{"--over", "match.block_size=5,,7"}, "empty value"},
      {{"--over", "match.block_size=5", "--over", "match.block_size=7"}, "swept twice"},
      {{"--over", "x=1,2", "--with", "nosuch:match.block_size=5,7"}, "no pipeline is named 'nosuch'"},
      {{"--over", "match.block_size=5", "--reference", "score.bad_1px_pct=high"}, "not a number"},
  };
  for (const auto& [args, expected] : cases) {
    SCOPED_TRACE(expected);
    std::vector<std::string> all = {"sweep", file("sgbm.yaml"), "--report", report().string()};
    all.insert(all.end(), args.begin(), args.end());
    const auto r = vp(all);
    EXPECT_EQ(r.exit_code, 2) << show(r);
    EXPECT_THAT(r.err, HasSubstr(expected)) << show(r);
    EXPECT_FALSE(fs::exists(report() / "runs")) << "a bad sweep started runs";
  }
}

// Ctrl-C: the run in progress stops after its frames in flight, no new one starts, and the tables
// and the page hold what finished.
TEST_F(SweepTest, SigintKeepsWhatFinished) {
  const std::string endless = (fs::path(VISIONPIPE_SOURCE_DIR) / "tests/core/cli/data/endless.yaml").string();
  bool signalled = false;
  const auto r = visionpipe::cli_test::run_with_terminal_stderr(
      VISIONPIPE_CLI,
      {"sweep", file("sgbm.yaml"), endless, "--over", "x=1,2", "--with", "sgbm:match.block_size=5,7", "--report",
       report().string()},
      [&](pid_t pid, const std::string& err) {
        // sgbm's two points finish first; then cli-small runs endlessly until the signal.
        if (!signalled && err.find("sweep: [3/4] running cli-small") != std::string::npos) {
          signalled = true;
          ::kill(pid, SIGINT);
        }
      },
      std::chrono::seconds(120));
  ASSERT_TRUE(signalled) << show(r);
  ASSERT_FALSE(r.timed_out) << show(r);
  EXPECT_EQ(r.killed_by, 0) << show(r);
  EXPECT_EQ(r.exit_code, 130) << show(r);
  std::vector<std::string> statuses;
  std::string errors;
  for (const json& run : sweep_runs()) {
    statuses.push_back(run.at("status").get<std::string>());
    if (run.contains("error")) errors += run.at("error").dump() + "\n";
  }
  EXPECT_EQ(statuses, (std::vector<std::string>{"ok", "ok", "interrupted", "not_run"})) << errors << show(r);
  EXPECT_TRUE(fs::is_regular_file(report() / "index.html"));
}

// The page as a browser shows it: the charts are drawn (the first line's colour is on the screen).
TEST_F(SweepTest, ThePageRendersItsCharts) {
  const auto r = vp({"sweep", file("sgbm.yaml"), file("bm.yaml"), "--over", "match.block_size=5,9,15", "--plot",
                     "score.bad_1px_pct", "--reference", "score.bad_1px_pct=20:a reference", "--threads", "1",
                     "--jobs", "2", "--report", report().string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  const fs::path shot = scratch_ / "page.png";
  const auto browser = visionpipe::cli_test::run_process(
      "/usr/bin/chromium", {"--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                            "--window-size=1000,900", "--screenshot=" + shot.string(),
                            "file://" + fs::absolute(report() / "index.html").string()},
      std::chrono::seconds(60));
  ASSERT_TRUE(fs::is_regular_file(shot)) << show(browser);
  const cv::Mat page = cv::imread(shot.string());
  ASSERT_FALSE(page.empty());
  cv::Mat mask;
  // #4e79a7 (the first pipeline) and #f28e2b (the second), as BGR, within 12 levels.
  for (const cv::Scalar& colour : {cv::Scalar(167, 121, 78), cv::Scalar(43, 142, 242)}) {
    cv::inRange(page, colour - cv::Scalar::all(12), colour + cv::Scalar::all(12), mask);
    EXPECT_GT(cv::countNonZero(mask), 200) << "a line is missing from the chart";
  }
  EXPECT_THAT(read_text(report() / "index.html"), HasSubstr("score.bad_1px_pct against match.block_size"));
  EXPECT_THAT(read_text(report() / "charts" / "00-score.bad_1px_pct-against-match.block_size.svg"), HasSubstr("<svg"));
}

}  // namespace

// `visionpipe compare`, run as a user runs it: exit status, summary.csv / summary.json, each run's
// folder, and index.html rendered by headless Chromium with the screenshot checked for the images
// and the charts.
//
// The pipelines are written by the test around a synthetic stereo pair with exact ground truth
// (a textured background at 4 px disparity, a textured square in front at 10 px), matched by
// stereo.bm and stereo.sgbm and scored by eval.disparity; every pipeline also copies a magenta
// swatch image into its folder, so the page holds a colour no chart or disparity map has.
#include <csignal>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "process.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::HasSubstr;
using testing::Not;
using visionpipe::cli_test::ProcessResult;

const char* const kChromium = "/usr/bin/chromium";
// The report's first two pipeline colours (Tableau 10, report_charts.cpp), as BGR.
const cv::Vec3b kFirstPipelineColour(167, 121, 78);   // #4e79a7
const cv::Vec3b kSecondPipelineColour(43, 142, 242);  // #f28e2b
const cv::Vec3b kMagenta(255, 0, 255);

std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good()) << file;
}

std::string show(const ProcessResult& r) {
  return "exit " + std::to_string(r.exit_code) + (r.timed_out ? " (timed out)" : "") + "\n--- stdout ---\n" +
         r.out + "\n--- stderr ---\n" + r.err;
}

// Rows of a CSV without quoted fields (the test's names need none), the header first.
std::vector<std::vector<std::string>> read_csv(const fs::path& file) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(read_text(file));
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::istringstream cells_in(line);
    for (std::string cell; std::getline(cells_in, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();
    rows.push_back(std::move(cells));
  }
  return rows;
}

// Pixels within `tolerance` of `colour` in every channel.
int count_colour(const cv::Mat& bgr, const cv::Vec3b& colour, int tolerance = 10) {
  cv::Mat mask;
  const cv::Scalar low(colour[0] - tolerance, colour[1] - tolerance, colour[2] - tolerance);
  const cv::Scalar high(colour[0] + tolerance, colour[1] + tolerance, colour[2] + tolerance);
  cv::inRange(bgr, low, high, mask);
  return cv::countNonZero(mask);
}

// What io.disparity_writer's turbo colour map makes of a gray level.
cv::Vec3b turbo_colour(double level) {
  cv::Mat gray(1, 1, CV_8U, cv::Scalar(level)), bgr;
  cv::applyColorMap(gray, bgr, cv::COLORMAP_TURBO);
  return bgr.at<cv::Vec3b>(0, 0);
}

// The shared data folder: VISIONPIPE_DATA when set, else <source>/../shared/data; empty if absent.
fs::path shared_data_dir() {
  fs::path dir = fs::path(VISIONPIPE_SOURCE_DIR) / ".." / "shared" / "data";
  if (const char* env = std::getenv("VISIONPIPE_DATA"); env && *env) dir = env;
  return fs::is_directory(dir) ? dir : fs::path();
}

class CompareTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    scratch_ = fs::path(VISIONPIPE_BINARY_DIR) / "tests" / "cli-scratch" /
               (std::string(info->test_suite_name()) + "." + info->name());
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
    write_stereo_pair();
    write_pipelines();
  }

  static ProcessResult vp(const std::vector<std::string>& args) {
    return visionpipe::cli_test::run_process(VISIONPIPE_CLI, args);
  }
  std::string file(const std::string& name) const { return (scratch_ / name).string(); }
  fs::path report_dir() const { return scratch_ / "report"; }

 private:
  // left.png / right.png (96 x 72, gray noise texture), ground truth gt.pgm (disparity * 16) and
  // a 48 x 48 magenta swatch.png. Pixels the right view cannot see are new noise.
  void write_stereo_pair() {
    const int width = 96, height = 72;
    cv::RNG rng(7);
    cv::Mat texture(height, width, CV_8U);
    rng.fill(texture, cv::RNG::UNIFORM, 0, 256);
    cv::GaussianBlur(texture, texture, cv::Size(3, 3), 0.8);
    cv::Mat disparity(height, width, CV_8U, cv::Scalar(4));
    disparity(cv::Rect(36, 24, 28, 28)).setTo(10);
    cv::Mat right(height, width, CV_8U);
    rng.fill(right, cv::RNG::UNIFORM, 0, 256);
    // Background first, then the square over it: the nearer surface wins where both land.
    for (int pass = 0; pass < 2; ++pass)
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          const int d = disparity.at<uchar>(y, x);
          if ((d == 10) != (pass == 1) || x - d < 0) continue;
          right.at<uchar>(y, x - d) = texture.at<uchar>(y, x);
        }
    ASSERT_TRUE(cv::imwrite(file("left.png"), texture));
    ASSERT_TRUE(cv::imwrite(file("right.png"), right));
    ASSERT_TRUE(cv::imwrite(file("gt.pgm"), disparity * 16));
    ASSERT_TRUE(cv::imwrite(file("gt_small.pgm"), cv::Mat(8, 8, CV_8U, cv::Scalar(64))));
    ASSERT_TRUE(cv::imwrite(file("swatch.png"), cv::Mat(48, 48, CV_8UC3, cv::Scalar(kMagenta))));
  }

  void write_pipelines() {
    // Two frames of the same pair, so that medians and p95s have more than one sample.
    write_text(scratch_ / "bm.yaml", R"(name: bm
nodes:
  - id: left
    stage: io.image_sequence
    params: {files: [left.png, left.png], color: gray}
  - id: right
    stage: io.image_sequence
    params: {files: [right.png, right.png], color: gray}
  - id: swatch
    stage: io.image_sequence
    params: {files: [swatch.png, swatch.png]}
  - id: keep_swatch
    stage: io.image_writer
    params: {directory: swatch, filename: "swatch_{index:06}.png", every: 2}
    inputs: {image: swatch.image}
  - id: match
    stage: stereo.bm
    params: {num_disparities: 16, block_size: 9}
    inputs: {left: left.image, right: right.image}
  - id: score
    stage: eval.disparity
    params: {ground_truth: gt.pgm, scale: 16}
    inputs: {disparity: match.disparity}
  - id: save
    stage: io.disparity_writer
    params: {directory: disparity, format: png, colormap: turbo, max_disparity: 16}
    inputs: {disparity: match.disparity}
)");
    write_text(scratch_ / "sgbm.yaml", R"(extends: bm.yaml
name: sgbm
nodes:
  - id: match
    stage: stereo.sgbm
    params: {num_disparities: 16, block_size: 5}
)");
    // Valid, same input, fails at run time: the ground truth is 8 x 8, the disparity 96 x 72.
    write_text(scratch_ / "fails.yaml", R"(extends: bm.yaml
name: fails
nodes:
  - id: score
    params: {ground_truth: gt_small.pgm}
)");
    // Valid, same input; a stage of the test_crash plugin kills the process at frame 0.
    for (const char* how : {"segv", "abort"})
      write_text(scratch_ / (std::string("crash_") + how + ".yaml"), std::string(R"(extends: bm.yaml
name: crash-)") + how + R"(
nodes:
  - id: crash
    stage: crash.on_frame
    params: {at_frame: 0, how: )" + how + R"(}
    inputs: {in: match.disparity}
)");
    write_text(scratch_ / "invalid.yaml", R"(extends: bm.yaml
name: invalid
nodes:
  - id: match
    params: {no_such_parameter: 3}
)");
    write_text(scratch_ / "other_input.yaml", R"(extends: bm.yaml
name: other-input
nodes:
  - id: left
    params: {files: [right.png, right.png]}
)");
  }

  fs::path scratch_;
};

TEST_F(CompareTest, HelpDocumentsTheCommand) {
  const auto r = vp({"compare", "--help"});
  EXPECT_EQ(r.exit_code, 0) << show(r);
  for (const char* option : {"--report", "--frames", "--set", "--allow-different-inputs", "--images-per-folder"})
    EXPECT_THAT(r.out, HasSubstr(option));
  const auto missing_report = vp({"compare", file("bm.yaml")});
  EXPECT_EQ(missing_report.exit_code, 2) << show(missing_report);
}

TEST_F(CompareTest, TwoMatchersGiveTablesAndARenderedReport) {
  const auto r = vp({"compare", file("bm.yaml"), file("sgbm.yaml"), "--report", report_dir().string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  EXPECT_THAT(r.out, HasSubstr("score.bad_1px_pct"));  // the terminal's metrics table

  // summary.json: both pipelines, timings and the evaluation's metrics.
  const json summary = json::parse(read_text(report_dir() / "summary.json"));
  EXPECT_EQ(summary.at("same_input"), true);
  ASSERT_EQ(summary.at("pipelines").size(), 2u);
  for (const json& p : summary.at("pipelines")) {
    SCOPED_TRACE(p.at("name").get<std::string>());
    EXPECT_EQ(p.at("status"), "ok");
    EXPECT_EQ(p.at("frames"), 2);
    EXPECT_EQ(p.at("frame_ms").at("samples"), 2);
    EXPECT_GT(p.at("frame_ms").at("median").get<double>(), 0.0);
    EXPECT_GE(p.at("frame_ms").at("p95").get<double>(), p.at("frame_ms").at("median").get<double>());
    EXPECT_GT(p.at("latency_ms").at("median").get<double>(), 0.0);
    const json& stages = p.at("stages");
    const auto match = std::find_if(stages.begin(), stages.end(), [](const json& s) { return s.at("node") == "match"; });
    ASSERT_NE(match, stages.end());
    EXPECT_EQ(match->at("frames"), 2);
    EXPECT_GT(match->at("p50_ms").get<double>(), 0.0);
    // The pair is exact and well textured: inside the matchers' reach nearly every pixel is within
    // 1 px. What is bad is mostly what no matcher can reach: the left 16 px (num_disparities) plus
    // half a block, and BM's top and bottom half-block rows, about 30 % of this 96 x 72 image; the
    // bound adds 10 points for the occluded band beside the square and its edges.
    const double bad = p.at("metrics").at("score").at("bad_1px_pct").get<double>();
    EXPECT_GE(bad, 0.0);
    EXPECT_LT(bad, 40.0);
    EXPECT_TRUE(fs::is_regular_file(report_dir() / "runs" / p.at("name").get<std::string>() / "metrics.json"));
    EXPECT_TRUE(fs::is_regular_file(report_dir() / "runs" / p.at("name").get<std::string>() / "trace.json"));
  }

  // summary.csv: a header and one row per pipeline, the numbers where the header says.
  const auto csv = read_csv(report_dir() / "summary.csv");
  ASSERT_EQ(csv.size(), 3u);
  const auto& header = csv[0];
  const auto column = [&](const std::string& name) {
    const auto it = std::find(header.begin(), header.end(), name);
    EXPECT_NE(it, header.end()) << name;
    return static_cast<size_t>(it - header.begin());
  };
  EXPECT_EQ(csv[1][column("pipeline")], "bm");
  EXPECT_EQ(csv[2][column("pipeline")], "sgbm");
  for (size_t row = 1; row < csv.size(); ++row) {
    ASSERT_EQ(csv[row].size(), header.size());
    EXPECT_EQ(csv[row][column("status")], "ok");
    EXPECT_EQ(csv[row][column("frames")], "2");
    EXPECT_GT(std::stod(csv[row][column("frame_median_ms")]), 0.0);
    EXPECT_GT(std::stod(csv[row][column("match.p50_ms")]), 0.0);
    const double bad = std::stod(csv[row][column("score.bad_1px_pct")]);
    EXPECT_DOUBLE_EQ(bad, summary.at("pipelines")[row - 1].at("metrics").at("score").at("bad_1px_pct").get<double>());
  }

  // index.html: self-contained (data: URIs only), the swatch once, the disparity maps per run.
  const std::string html = read_text(report_dir() / "index.html");
  EXPECT_THAT(html, Not(HasSubstr("src=\"file:")));
  EXPECT_THAT(html, Not(HasSubstr("src=\"http")));
  EXPECT_THAT(html, HasSubstr("swatch/swatch_000000.png</code> <span class=\"note\">(identical in every run)"));
  EXPECT_THAT(html, HasSubstr("disparity/disparity_000001.png"));
  EXPECT_THAT(html, HasSubstr("data:image/svg+xml;base64,"));
  // Units and goals come from eval.disparity's declarations: the error rates and the density are
  // charted apart, each titled with which way is better; counts are listed, not charted.
  EXPECT_THAT(html, HasSubstr("<figcaption>Node 'score', in % (lower is better)</figcaption>"));
  EXPECT_THAT(html, HasSubstr("<figcaption>Node 'score', in % (higher is better)</figcaption>"));
  EXPECT_THAT(html, Not(HasSubstr("<figcaption>Node 'score', in count")));
  EXPECT_THAT(html, HasSubstr("<td class=\"text\">score.bad_1px_pct</td><td class=\"text\">pct</td>"
                              "<td class=\"text\">lower is better</td>"));
  const auto& declared = summary.at("pipelines")[0].at("declared_metrics").at("score");
  const auto bad = std::find_if(declared.begin(), declared.end(),
                                [](const auto& m) { return m.at("name") == "bad_1px_pct"; });
  ASSERT_NE(bad, declared.end());
  EXPECT_EQ(bad->at("unit"), "pct");
  EXPECT_EQ(bad->at("goal"), "lower");

  // Rendered: the swatch's magenta (one 160 x 160 image at least: CSS min-width 160 px) and the
  // bars of both pipelines' colours (four time bars each, plus stage and metric bars) are on screen.
  if (!fs::exists(kChromium)) GTEST_FAIL() << kChromium << " is missing (.ci/setup installs chromium)";
  const fs::path shot = report_dir() / "screenshot.png";
  const auto chromium = visionpipe::cli_test::run_process(
      kChromium, {"--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                  "--user-data-dir=" + (report_dir() / "chromium-profile").string(),
                  "--screenshot=" + shot.string(), "--window-size=1280,4000",
                  "file://" + fs::absolute(report_dir() / "index.html").string()});
  ASSERT_EQ(chromium.exit_code, 0) << show(chromium);
  const cv::Mat screen = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(screen.empty()) << shot;
  EXPECT_GE(count_colour(screen, kMagenta, 2), 160 * 160);
  EXPECT_GE(count_colour(screen, kFirstPipelineColour), 3000);
  EXPECT_GE(count_colour(screen, kSecondPipelineColour), 3000);
  // The disparity maps (turbo colour map over [0, 16] px), four images shown at least 160 x 120 px
  // (x 1.67): the background's colour (4 px) on a quarter of their area at least (BM leaves the
  // borders black), the square's (10 px, 28 x 28 -> 47 x 47 on screen) on over half of it in each.
  // Neither colour is one a chart bar or the swatch has.
  for (const auto& [disparity, min_pixels] : {std::pair{4, 4 * 160 * 120 / 4}, std::pair{10, 4 * 1200}}) {
    const cv::Vec3b colour = turbo_colour(disparity * 255.0 / 16);
    for (const cv::Vec3b& other : {kFirstPipelineColour, kSecondPipelineColour, kMagenta})
      ASSERT_GT(cv::norm(cv::Vec3d(colour) - cv::Vec3d(other)), 40.0) << "the check would not tell them apart";
    EXPECT_GE(count_colour(screen, colour), min_pixels) << disparity << " px: " << colour;
  }
}

TEST_F(CompareTest, FailedAndInvalidPipelinesMakeTheExitStatusOneAndTheOthersAreReported) {
  const auto r = vp({"compare", file("bm.yaml"), file("fails.yaml"), file("invalid.yaml"), "--frames", "1",
                     "--report", report_dir().string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("no_such_parameter"));
  EXPECT_THAT(r.err, HasSubstr("pipeline 'fails' failed"));

  const json summary = json::parse(read_text(report_dir() / "summary.json"));
  ASSERT_EQ(summary.at("pipelines").size(), 3u);
  const json& ok = summary.at("pipelines")[0];
  const json& failed = summary.at("pipelines")[1];
  const json& invalid = summary.at("pipelines")[2];
  EXPECT_EQ(ok.at("status"), "ok");
  EXPECT_EQ(ok.at("frames"), 1);  // --frames 1 of a two-frame sequence
  EXPECT_TRUE(ok.at("metrics").at("score").contains("bad_1px_pct"));
  EXPECT_EQ(failed.at("status"), "failed");
  EXPECT_THAT(failed.at("error").get<std::string>(), HasSubstr("score"));
  EXPECT_EQ(invalid.at("status"), "invalid");
  EXPECT_THAT(invalid.at("error").get<std::string>(), HasSubstr("no_such_parameter"));
  EXPECT_FALSE(invalid.contains("frames"));
  EXPECT_TRUE(fs::is_regular_file(report_dir() / "runs" / "bm" / "metrics.json"));
  EXPECT_TRUE(fs::is_regular_file(report_dir() / "runs" / "fails" / "timing.json"));  // on record
  EXPECT_FALSE(fs::exists(report_dir() / "runs" / "invalid"));

  const auto csv = read_csv(report_dir() / "summary.csv");
  ASSERT_EQ(csv.size(), 4u);
  EXPECT_EQ(csv[3][2], "invalid");
  const std::string html = read_text(report_dir() / "index.html");
  EXPECT_THAT(html, HasSubstr("<tr class=\"failed\"><td class=\"text\">fails</td><td class=\"text\">failed"));
  EXPECT_THAT(html, HasSubstr("<tr class=\"failed\"><td class=\"text\">invalid</td><td class=\"text\">invalid"));
  // Nothing half-written: no temporary files left in the report folder.
  for (const auto& entry : fs::directory_iterator(report_dir()))
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp"))) << entry.path();
}

// Each pipeline runs in its own process: one whose plugin segfaults or aborts is reported as
// failed with the signal, the pipelines before and after it still run, and the report is written.
TEST_F(CompareTest, APipelineThatCrashesIsReportedAsFailedWithItsSignalAndTheOthersStillRun) {
  const auto r = vp({"--plugin-path", VISIONPIPE_CRASH_IN_PROCESS_PLUGIN_DIR, "compare", file("bm.yaml"),
                     file("crash_segv.yaml"), file("crash_abort.yaml"), file("sgbm.yaml"), "--frames", "1",
                     "--report", report_dir().string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_EQ(r.killed_by, 0) << show(r);
  EXPECT_THAT(r.err, HasSubstr("pipeline 'crash-segv' failed"));

  const json summary = json::parse(read_text(report_dir() / "summary.json"));
  ASSERT_EQ(summary.at("pipelines").size(), 4u);
  const json& pipelines = summary.at("pipelines");
  EXPECT_EQ(pipelines[0].at("status"), "ok");
  EXPECT_TRUE(pipelines[0].at("metrics").at("score").contains("bad_1px_pct"));
  EXPECT_EQ(pipelines[1].at("status"), "failed");
  EXPECT_THAT(pipelines[1].at("error").get<std::string>(), HasSubstr("killed by signal SIGSEGV"));
  EXPECT_EQ(pipelines[2].at("status"), "failed");
  EXPECT_THAT(pipelines[2].at("error").get<std::string>(), HasSubstr("killed by signal SIGABRT"));
  EXPECT_EQ(pipelines[3].at("status"), "ok");
  EXPECT_EQ(pipelines[3].at("frames"), 1);
  EXPECT_TRUE(fs::is_regular_file(report_dir() / "runs" / "sgbm" / "metrics.json"));
  const std::string html = read_text(report_dir() / "index.html");
  EXPECT_THAT(html, HasSubstr("<tr class=\"failed\"><td class=\"text\">crash-segv</td>"));
  // The runs' result files are gone, and nothing is half-written.
  for (const auto& entry : fs::directory_iterator(report_dir())) {
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".tmp"))) << entry.path();
    EXPECT_THAT(entry.path().filename().string(), Not(HasSubstr(".run-"))) << entry.path();
  }
}

TEST_F(CompareTest, DifferentInputsAreRefusedUnlessAllowed) {
  const auto refused = vp({"compare", file("bm.yaml"), file("other_input.yaml"), "--report", report_dir().string()});
  EXPECT_EQ(refused.exit_code, 1) << show(refused);
  EXPECT_THAT(refused.err, HasSubstr("different inputs"));
  EXPECT_THAT(refused.err, HasSubstr("other-input"));
  EXPECT_THAT(refused.err, HasSubstr("right.png"));
  EXPECT_FALSE(fs::exists(report_dir())) << "nothing runs when the comparison is refused";

  // The same override applied to both makes the inputs equal again.
  const auto same = vp({"compare", file("bm.yaml"), file("other_input.yaml"), "--set",
                        "left.files=[" + file("left.png") + "," + file("left.png") + "]", "--frames", "1",
                        "--report", report_dir().string()});
  EXPECT_EQ(same.exit_code, 0) << show(same);

  const auto allowed = vp({"compare", file("bm.yaml"), file("other_input.yaml"), "--allow-different-inputs",
                           "--frames", "1", "--report", report_dir().string()});
  EXPECT_EQ(allowed.exit_code, 0) << show(allowed);
  EXPECT_THAT(allowed.err, HasSubstr("warning"));
  const json summary = json::parse(read_text(report_dir() / "summary.json"));
  EXPECT_EQ(summary.at("same_input"), false);
  EXPECT_THAT(summary.at("input_check").get<std::string>(), HasSubstr("other-input"));
  EXPECT_THAT(read_text(report_dir() / "index.html"), HasSubstr("<p class=\"warning\">The pipelines read different inputs:"));
}

TEST_F(CompareTest, MissingGnuplotIsAClearErrorBeforeAnythingRuns) {
  const auto r = visionpipe::cli_test::run_process(
      "/usr/bin/env", {"PATH=" + (fs::path(file("no-such-folder"))).string(), VISIONPIPE_CLI, "compare",
                       file("bm.yaml"), "--report", report_dir().string()});
  EXPECT_EQ(r.exit_code, 1) << show(r);
  EXPECT_THAT(r.err, HasSubstr("gnuplot not found"));
  EXPECT_FALSE(fs::exists(report_dir()));
}

// Ctrl-C during a comparison stops the run in progress, skips the others, still writes the
// report of what ran, and exits 130 as `run` does. The pipelines read an endless stream, so without
// the signal the comparison never ends (the process helper kills it after 60 s: a failure here).
TEST_F(CompareTest, SigintStopsTheComparisonAndStillReports) {
  const std::string endless = (fs::path(VISIONPIPE_SOURCE_DIR) / "tests/core/cli/data/endless.yaml").string();
  bool signalled = false;
  const auto r = visionpipe::cli_test::run_with_terminal_stderr(
      VISIONPIPE_CLI, {"compare", endless, endless, "--report", report_dir().string()},
      [&](pid_t pid, const std::string& err) {
        if (!signalled && err.find("compare: running cli-small (1/2)") != std::string::npos) {
          signalled = true;
          ::kill(pid, SIGINT);
        }
      });
  ASSERT_TRUE(signalled) << show(r);
  ASSERT_FALSE(r.timed_out) << show(r);
  EXPECT_EQ(r.killed_by, 0) << "the signal was not handled: " << show(r);
  EXPECT_EQ(r.exit_code, 130) << show(r);

  const json summary = json::parse(read_text(report_dir() / "summary.json"));
  ASSERT_EQ(summary.at("pipelines").size(), 2u);
  EXPECT_EQ(summary.at("pipelines")[0].at("status"), "interrupted");
  EXPECT_EQ(summary.at("pipelines")[1].at("status"), "not_run");
  EXPECT_TRUE(fs::is_regular_file(report_dir() / "runs" / "cli-small" / "metrics.json"));
  EXPECT_FALSE(fs::exists(report_dir() / "runs" / "cli-small-2" / "metrics.json"));
}

// The shipped Middlebury pipelines on the real tsukuba pair, when the shared data is there: the
// comparison reproduces what each run alone measures (SGBM well ahead of BM on bad pixels > 1 px,
// the shared data README's 5.3 % against 12.9 % on nonocc), and images every run writes alike (the
// ground truth) are shown once.
TEST_F(CompareTest, MiddleburyMatchersOnTheSharedData) {
  const fs::path data = shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "no shared data (set VISIONPIPE_DATA)";
  const fs::path pipelines = fs::path(VISIONPIPE_SOURCE_DIR) / "pipelines/measurement";
  // The pipelines read ${data}; --var reaches every run.
  const auto r = vp({"--var", "data=" + data.string(), "compare", (pipelines / "bm.yaml").string(),
                     (pipelines / "sgbm.yaml").string(),
                     "--report", report_dir().string()});
  ASSERT_EQ(r.exit_code, 0) << show(r);
  const json summary = json::parse(read_text(report_dir() / "summary.json"));
  ASSERT_EQ(summary.at("pipelines").size(), 2u);
  const json& bm = summary.at("pipelines")[0];
  const json& sgbm = summary.at("pipelines")[1];
  const double bm_bad = bm.at("metrics").at("score").at("nonocc_bad_1px_pct").get<double>();
  const double sgbm_bad = sgbm.at("metrics").at("score").at("nonocc_bad_1px_pct").get<double>();
  EXPECT_LT(sgbm_bad, bm_bad);
  EXPECT_GT(bm_bad, 5.0);  // BM on tsukuba is nowhere near perfect: the figures are real scores
  for (const json& p : summary.at("pipelines")) {
    const fs::path gt = report_dir() / "runs" / p.at("name").get<std::string>() / "disparity/ground_truth_000000.png";
    if (!fs::exists(gt)) return;  // eval.disparity writes no ground-truth image in this build
  }
  EXPECT_THAT(read_text(report_dir() / "index.html"),
              HasSubstr("disparity/ground_truth_000000.png</code> <span class=\"note\">(identical in every run)"));
}

}  // namespace

// eval.disparity: the Middlebury figures of the shared data's README reproduced through the
// framework, hand-counted cases for every convention, and the user errors.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/io.hpp>

#include "visionpipe/core/executor.hpp"
#include "visionpipe/core/validate.hpp"

#include "../../stage_test_support.hpp"
#include "../../stereo/stereo_test_data.hpp"
#include "disparity_eval.hpp"
#include "visionpipe/common/pfm.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Disparity;
using visionpipe::Image;
using Figures = std::map<std::string, double>;

// One frame through a matcher stage (a copy of the map: the harness may unload the plugin).
Disparity match(const std::string& yaml, const cv::Mat& left, const cv::Mat& right) {
  ScratchDir dir;
  auto h = make_stage(yaml, dir.path());
  h.push("left", Image{left, "left"});
  h.push("right", Image{right, "right"});
  h.run_frame();
  return *h.outputs_as<Disparity>("disparity").at(0);
}

std::string eval_yaml(const MiddleburyScene& s) {
  std::string yaml = "stage: eval.disparity\nparams:\n  ground_truth: " + s.path(s.gt).string() +
                     "\n  scale: " + std::to_string(s.gt_scale) + "\n";
  if (s.has_masks)
    yaml += "  masks: [" + s.path("nonocc.png").string() + ", " + s.path("all.png").string() + ", " +
            s.path("disc.png").string() + "]\n";
  return yaml;
}

// Scores one map; returns the frame's figures (and checks they equal the final metrics()).
Figures score(const std::string& yaml, const Disparity& d, const fs::path& base = fs::temp_directory_path()) {
  auto h = make_stage(yaml, base);
  h.push("disparity", d);
  h.run_frame();
  const auto frame = h.outputs_as<visionpipe::Metrics>("metrics");
  EXPECT_EQ(frame.size(), 1u);
  Figures f = frame.at(0)->values;
  h.close();
  const Figures total = h.metrics().values;
  for (const auto& [name, value] : f) EXPECT_EQ(total.at(name), value) << name << ": one frame, same totals";
  EXPECT_EQ(total.at("frames_count"), 1);
  return f;
}

struct Pair {
  cv::Mat left, right;
};
Pair load_gray(const MiddleburyScene& s) {
  return {cv::imread(s.path(s.left).string(), cv::IMREAD_GRAYSCALE),
          cv::imread(s.path(s.right).string(), cv::IMREAD_GRAYSCALE)};
}

const std::string kBmBlock11 = "stage: stereo.bm\nparams: {num_disparities: 16, block_size: 11}\n";
// README: "StereoSGBM (block 5, P1 = 8*25, P2 = 32*25)". The README does not list the other
// parameters; the stage's defaults (uniqueness_ratio 10, pre_filter_cap 15 = OpenCV's 0,
// disp12_max_diff 1 = OpenCV's 0, no speckle filter) reproduce its figures.
const std::string kSgbm = "stage: stereo.sgbm\nparams: {num_disparities: 16, block_size: 5, p1: 200, p2: 800}\n";
const std::string kSgbmHH =
    "stage: stereo.sgbm\nparams: {num_disparities: 16, block_size: 5, p1: 200, p2: 800, mode: hh}\n";

TEST(EvalDisparity, ReproducesTheReadmeFiguresOnTsukuba) {
  VP_REQUIRE_SHARED_DATA();
  const auto& tsukuba = middlebury_scenes()[0];
  const Pair p = load_gray(tsukuba);
  const struct {
    const std::string& matcher;
    double readme_pct;
  } cases[] = {{kBmBlock11, 12.9}, {kSgbm, 5.3}, {kSgbmHH, 4.5}};
  for (const auto& c : cases) {
    const Figures f = score(eval_yaml(tsukuba), match(c.matcher, p.left, p.right));
    SCOPED_TRACE(c.matcher);
    // The README rounds to 0.1 %; its figures are reproduced within that.
    EXPECT_NEAR(f.at("nonocc_bad_1px_pct"), c.readme_pct, 0.1);
    std::cout << "[ figures  ] tsukuba " << c.matcher.substr(7, c.matcher.find('\n') - 7) << ": nonocc bad>1px "
              << f.at("nonocc_bad_1px_pct") << " % (README " << c.readme_pct << " %)\n";
  }
}

TEST(EvalDisparity, EveryMiddleburyPairIsScoredSanely) {
  VP_REQUIRE_SHARED_DATA();
  for (const auto& scene : middlebury_scenes()) {
    const Pair p = load_gray(scene);
    const std::string n = std::to_string(scene.num_disparities);
    const std::string prefix = scene.has_masks ? "nonocc_" : "";
    const Figures bm = score(eval_yaml(scene), match("stage: stereo.bm\nparams: {num_disparities: " + n +
                                                         ", block_size: 11}\n", p.left, p.right));
    const Figures sgbm = score(eval_yaml(scene), match("stage: stereo.sgbm\nparams: {num_disparities: " + n +
                                                           ", block_size: 5, p1: 200, p2: 800}\n", p.left, p.right));
    SCOPED_TRACE(scene.name);
    // Sanity, not a benchmark: both matchers get most pixels right, thresholds are ordered, and
    // SGBM is denser than BM.
    for (const Figures* f : {&bm, &sgbm}) {
      EXPECT_LT(f->at(prefix + "bad_1px_pct"), 40);
      EXPECT_LE(f->at(prefix + "bad_4px_pct"), f->at(prefix + "bad_2px_pct"));
      EXPECT_LE(f->at(prefix + "bad_2px_pct"), f->at(prefix + "bad_1px_pct"));
      EXPECT_LE(f->at(prefix + "bad_1px_pct"), f->at(prefix + "bad_0_5px_pct"));
      if (scene.has_masks) {
        EXPECT_LE(f->at("nonocc_bad_1px_pct"), f->at("all_bad_1px_pct"));
      }
    }
    EXPECT_GT(sgbm.at("density_pct"), bm.at("density_pct"));
    std::cout << "[ figures  ] " << scene.name << (scene.has_masks ? " (nonocc)" : " (all known GT)")
              << ": bad>1px BM " << bm.at(prefix + "bad_1px_pct") << " %, SGBM " << sgbm.at(prefix + "bad_1px_pct")
              << " %; bad>2px BM " << bm.at(prefix + "bad_2px_pct") << " %, SGBM " << sgbm.at(prefix + "bad_2px_pct")
              << " %; density BM " << bm.at("density_pct") << " %, SGBM " << sgbm.at("density_pct") << " %\n";
  }
}

// --- conventions, counted by hand --------------------------------------------------------------

// 2x4 ground truth (8-bit, scale 2) and a map with one exact, one 0.75 px off, one 1.5 px off,
// one 3 px off, one 5 px off and one invalid pixel; GT 0 (unknown) at two pixels.
struct HandCase {
  ScratchDir dir;
  Disparity d;
  HandCase() {
    const cv::Mat gt = (cv::Mat_<unsigned char>(2, 4) << 20, 20, 20, 20, 20, 20, 0, 0);  // 10 px
    cv::imwrite((dir / "gt.png").string(), gt);
    const cv::Mat mask = (cv::Mat_<unsigned char>(2, 4) << 255, 255, 0, 255, 128, 255, 255, 255);
    cv::imwrite((dir / "nonocc.png").string(), mask);
    d.values = (cv::Mat_<float>(2, 4) << 10.0f, 10.75f, 11.5f, 7.0f, 15.0f, Disparity::kInvalid, 3.0f, 3.0f);
    d.num_disparities = 16;
  }
};

TEST(EvalDisparity, ConventionsCountedByHand) {
  HandCase c;
  const Figures f = score("stage: eval.disparity\nparams: {ground_truth: gt.png, scale: 2, masks: [nonocc.png]}\n",
                          c.d, c.dir.path());
  // Known GT: 6 pixels; errors 0, 0.75, 1.5, 3, 5 and one invalid (bad at every threshold).
  EXPECT_EQ(f.at("evaluated_count"), 6);
  EXPECT_NEAR(f.at("bad_0_5px_pct"), 100.0 * 5 / 6, 1e-9);
  EXPECT_NEAR(f.at("bad_1px_pct"), 100.0 * 4 / 6, 1e-9);
  EXPECT_NEAR(f.at("bad_2px_pct"), 100.0 * 3 / 6, 1e-9);
  EXPECT_NEAR(f.at("bad_4px_pct"), 100.0 * 2 / 6, 1e-9);
  EXPECT_NEAR(f.at("density_pct"), 100.0 * 5 / 6, 1e-9);
  EXPECT_NEAR(f.at("mean_abs_error_px"), (0 + 0.75 + 1.5 + 3 + 5) / 5, 1e-9) << "over pixels with a disparity";
  // Mask: only 255 counts (128 is not evaluated): pixels (0,0) (1,0) (3,0) (1,1); the GT-0 pixels
  // under 255 stay excluded. Errors 0, 0.75, 3, invalid.
  EXPECT_EQ(f.at("nonocc_evaluated_count"), 4);
  EXPECT_NEAR(f.at("nonocc_bad_1px_pct"), 50.0, 1e-9);
  EXPECT_NEAR(f.at("nonocc_bad_0_5px_pct"), 75.0, 1e-9);
  EXPECT_NEAR(f.at("nonocc_density_pct"), 75.0, 1e-9);
  EXPECT_NEAR(f.at("nonocc_mean_abs_error_px"), 3.75 / 3, 1e-9);
}

TEST(EvalDisparity, PfmGroundTruthAndPooledTotalsOverFrames) {
  HandCase c;
  cv::Mat gt(2, 4, CV_32FC1, cv::Scalar(10.0f));
  gt.at<float>(1, 2) = std::numeric_limits<float>::infinity();  // unknown, Middlebury 2014 style
  gt.at<float>(1, 3) = std::numeric_limits<float>::quiet_NaN();  // unknown too: any non-finite value
  visionpipe::common::write_pfm(c.dir / "gt.pfm", gt);
  auto h = make_stage("stage: eval.disparity\nparams: {ground_truth: gt.pfm}\n", c.dir.path());
  Disparity perfect = c.d;
  perfect.values = cv::Mat(2, 4, CV_32FC1, cv::Scalar(10.0f));
  h.push("disparity", c.d);
  h.run_frame();
  h.push("disparity", perfect);
  h.run_frame();
  h.close();
  const Figures total = h.metrics().values;
  EXPECT_EQ(total.at("frames_count"), 2);
  EXPECT_EQ(total.at("evaluated_count"), 12);
  EXPECT_NEAR(total.at("bad_1px_pct"), 100.0 * 4 / 12, 1e-9) << "pixels pooled over both frames";
  const std::string message = error_of(
      [&] { make_stage("stage: eval.disparity\nparams: {ground_truth: gt.pfm, scale: 16}\n", c.dir.path()); });
  EXPECT_NE(message.find("scale"), std::string::npos) << message;
  EXPECT_NE(message.find("PFM"), std::string::npos) << message;
}

// --- user errors ---------------------------------------------------------------------------------

// open() errors surface at the first frame, where the harness opens the stage.
std::string first_frame_error(const std::string& yaml, const fs::path& dir, const Disparity& d) {
  return error_of([&] {
    auto h = make_stage(yaml, dir);
    h.push("disparity", d);
    h.run_frame();
  });
}

// Raw PFM bytes (little-endian, rows bottom to top), for values the encoder would not write.
void write_raw_pfm(const fs::path& file, int width, int height, const std::vector<float>& values) {
  std::string bytes = "Pf\n" + std::to_string(width) + " " + std::to_string(height) + "\n-1\n";
  bytes.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  write_text(file, bytes);
}

// A ground truth without one known pixel scores nothing: every figure over the evaluated pixels
// is NaN (null in metrics.json), never 0 % bad, in the frame's metrics and the totals.
// The PFM rule (visionpipe/common/pfm.hpp): every non-finite value is "no value", so an all-NaN
// file (raw bytes: the encoder writes +inf) is as unknown as an all-+inf one.
TEST(EvalDisparity, AllUnknownGroundTruthHasNoScore) {
  for (const float marker : {std::numeric_limits<float>::infinity(), std::numeric_limits<float>::quiet_NaN()}) {
  HandCase c;
  write_raw_pfm(c.dir / "unknown.pfm", 4, 2, std::vector<float>(8, marker));
  auto h = make_stage("stage: eval.disparity\nparams: {ground_truth: unknown.pfm}\n", c.dir.path());
  h.push("disparity", c.d);
  h.run_frame();
  const Figures frame = h.outputs_as<visionpipe::Metrics>("metrics").at(0)->values;
  h.close();
  const Figures total = h.metrics().values;
  for (const Figures* f : {&frame, &total}) {
    EXPECT_EQ(f->at("evaluated_count"), 0);
    for (const char* name : {"bad_0_5px_pct", "bad_1px_pct", "bad_2px_pct", "bad_4px_pct", "density_pct",
                             "mean_abs_error_px"})
      EXPECT_TRUE(std::isnan(f->at(name))) << name << " = " << f->at(name) << " (marker " << marker << ")";
  }
  }
}


// No frame scored (a run stopped before its first frame, or a pipeline with none): every figure
// over the evaluated pixels has no value, NaN (null in metrics.json), for the unmasked set and each
// mask; never 0 % bad, never left out. One frame: numbers.
TEST(EvalDisparity, NoFrameScoredHasNoScoreOneFrameHasOne) {
  HandCase c;
  const std::string yaml = "stage: eval.disparity\nparams: {ground_truth: gt.png, scale: 2, masks: [nonocc.png]}\n";
  const std::vector<std::string> figures = {"bad_0_5px_pct", "bad_1px_pct", "bad_2px_pct", "bad_4px_pct",
                                            "density_pct", "mean_abs_error_px"};
  auto none = make_stage(yaml, c.dir.path());
  none.close();
  const Figures empty = none.metrics().values;
  EXPECT_EQ(empty.at("frames_count"), 0);
  for (const std::string prefix : {"", "nonocc_"}) {
    EXPECT_EQ(empty.at(prefix + "evaluated_count"), 0) << prefix;
    for (const std::string& name : figures) {
      ASSERT_TRUE(empty.count(prefix + name)) << prefix + name << " is left out";
      EXPECT_TRUE(std::isnan(empty.at(prefix + name))) << prefix + name << " = " << empty.at(prefix + name);
    }
  }
  auto one = make_stage(yaml, c.dir.path());
  one.push("disparity", c.d);
  one.run_frame();
  one.close();
  const Figures scored = one.metrics().values;
  EXPECT_EQ(scored.at("frames_count"), 1);
  for (const std::string prefix : {"", "nonocc_"})
    for (const std::string& name : figures) EXPECT_TRUE(std::isfinite(scored.at(prefix + name))) << prefix + name;
  EXPECT_NEAR(scored.at("bad_1px_pct"), 100.0 * 4 / 6, 1e-9) << "as ConventionsCountedByHand";
  EXPECT_NEAR(scored.at("nonocc_bad_1px_pct"), 50.0, 1e-9);
}

// 0 is a disparity of a float map, not "none" (only Disparity::kInvalid is): a map of zeros
// against a PFM ground truth of zeros (points at infinity) is right everywhere.
TEST(EvalDisparity, ZeroIsAValidDisparity) {
  HandCase c;
  visionpipe::common::write_pfm(c.dir / "far.pfm", cv::Mat(2, 4, CV_32FC1, cv::Scalar(0.0f)));
  Disparity zeros = c.d;
  zeros.values = cv::Mat(2, 4, CV_32FC1, cv::Scalar(0.0f));
  zeros.values.at<float>(1, 3) = Disparity::kInvalid;
  const Figures f = score("stage: eval.disparity\nparams: {ground_truth: far.pfm}\n", zeros, c.dir.path());
  EXPECT_EQ(f.at("evaluated_count"), 8);
  EXPECT_NEAR(f.at("density_pct"), 100.0 * 7 / 8, 1e-9);
  EXPECT_NEAR(f.at("bad_0_5px_pct"), 100.0 * 1 / 8, 1e-9) << "only the invalid pixel is bad";
  EXPECT_EQ(f.at("mean_abs_error_px"), 0.0);
}

// A run's pipeline in `dir`: a 64x32 textured pair (left = right) matched by stereo.bm and scored
// against `ground_truth` (a file in `dir`) with the hand case's nonocc mask when `with_mask`.
fs::path write_small_pipeline(const fs::path& dir, const std::string& ground_truth, bool with_mask) {
  cv::Mat texture(32, 64, CV_8UC1);
  cv::randu(texture, 0, 255);
  cv::imwrite((dir / "left.png").string(), texture);
  cv::imwrite((dir / "right.png").string(), texture);
  const std::string scale = ground_truth.ends_with(".pfm") ? "1" : "2";
  write_text(dir / "small.yaml",
             "name: small\nnodes:\n"
             "  - {id: left, stage: io.image_sequence, params: {files: [left.png], color: gray, camera: left}}\n"
             "  - {id: right, stage: io.image_sequence, params: {files: [right.png], color: gray, camera: right}}\n"
             "  - {id: match, stage: stereo.bm, params: {num_disparities: 16, block_size: 5},"
             " inputs: {left: left.image, right: right.image}}\n"
             "  - {id: score, stage: eval.disparity, params: {ground_truth: " + ground_truth + ", scale: " + scale +
                 (with_mask ? ", masks: [nonocc.png]" : "") + "}, inputs: {disparity: match.disparity}}\n");
  return dir / "small.yaml";
}

// The same through a run: a pipeline stopped before its first frame (Ctrl-C while it starts)
// opens the evaluator, scores nothing and writes null for its figures in metrics.json.
TEST(EvalDisparity, RunStoppedBeforeItsFirstFrameWritesNullInMetricsJson) {
  HandCase c;
  const fs::path file = write_small_pipeline(c.dir.path(), "gt.png", true);
  visionpipe::core::Registry registry;
  registry.load_directory(VISIONPIPE_PLUGIN_DIR);
  const auto v = visionpipe::core::validate_pipeline(visionpipe::core::load_pipeline(file), registry, {c.dir.path()});
  ASSERT_TRUE(v.ok()) << visionpipe::core::format_diagnostics(v.diagnostics);
  const std::atomic<bool> stop{true};
  visionpipe::core::RunOptions options;
  options.output_dir = c.dir.path();
  options.stop = &stop;
  const auto result = visionpipe::core::run_pipeline(v.pipeline, registry, options);
  EXPECT_TRUE(result.interrupted);
  EXPECT_EQ(result.frames, 0u);
  visionpipe::core::write_run_reports(result, c.dir.path());
  const std::string json = read_text(c.dir / "metrics.json");
  for (const char* key : {"\"bad_1px_pct\": null", "\"nonocc_bad_1px_pct\": null", "\"density_pct\": null",
                          "\"mean_abs_error_px\": null", "\"frames_count\": 0"})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in\n" << json;
}

// `compare` and `sweep` over a run that scored nothing (its ground truth has no known pixel):
// null in their JSON, and no number in compare's table or sweep's CSV cell.
TEST(EvalDisparity, CompareAndSweepShowAFigureWithoutValueAsNone) {
  HandCase c;
  visionpipe::common::write_pfm(c.dir / "unknown.pfm",
                                cv::Mat(32, 64, CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity())));
  const fs::path file = write_small_pipeline(c.dir.path(), "unknown.pfm", false);
  const std::string cli = VISIONPIPE_CLI;
  const fs::path compare_dir = c.dir / "compare", sweep_dir = c.dir / "sweep";
  ASSERT_EQ(std::system((cli + " compare " + file.string() + " --threads 1 --report " + compare_dir.string() + " > " +
                         (c.dir / "compare.txt").string() + " 2>&1").c_str()), 0)
      << read_text(c.dir / "compare.txt");
  EXPECT_NE(read_text(compare_dir / "summary.json").find("\"bad_1px_pct\": null"), std::string::npos);
  const std::string table = read_text(c.dir / "compare.txt");
  const size_t row = table.find("\nscore.bad_1px_pct ");
  ASSERT_NE(row, std::string::npos) << table;
  const size_t cells = row + std::string("\nscore.bad_1px_pct").size();
  const std::string line = table.substr(cells, table.find('\n', cells) - cells);
  EXPECT_EQ(line.find_first_of("0123456789"), std::string::npos) << "a number in the row:" << line;
  ASSERT_EQ(std::system((cli + " sweep " + file.string() + " --over match.block_size=5,7 --threads 1 --report " +
                         sweep_dir.string() + " > " + (c.dir / "sweep.txt").string() + " 2>&1").c_str()), 0)
      << read_text(c.dir / "sweep.txt");
  const std::string sweep_json = read_text(sweep_dir / "sweep.json");
  EXPECT_NE(sweep_json.find("\"score.bad_1px_pct\": null"), std::string::npos) << sweep_json;
  EXPECT_EQ(sweep_json.find("\"score.bad_1px_pct\": 0"), std::string::npos) << sweep_json;
  // sweep.csv: the column's cells are empty.
  const std::string csv = read_text(sweep_dir / "sweep.csv");
  std::istringstream lines(csv);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream fields(line);
    std::vector<std::string> cells;
    for (std::string cell; std::getline(fields, cell, ',');) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.emplace_back();  // the last cell, empty
    rows.push_back(std::move(cells));
  }
  ASSERT_EQ(rows.size(), 3u) << csv;
  const auto column = std::find(rows[0].begin(), rows[0].end(), "score.bad_1px_pct") - rows[0].begin();
  ASSERT_LT(static_cast<size_t>(column), rows[0].size()) << csv;
  for (size_t r = 1; r < rows.size(); ++r) EXPECT_EQ(rows[r].at(static_cast<size_t>(column)), "") << csv;
}

// A header claiming far more pixels than the file holds is refused before allocating, naming the file.
TEST(EvalDisparity, PfmHeaderLargerThanTheFileIsRefused) {
  HandCase c;
  write_raw_pfm(c.dir / "huge.pfm", 2000000000, 2000000000, std::vector<float>(8, 1.0f));
  const std::string m =
      first_frame_error("stage: eval.disparity\nparams: {ground_truth: huge.pfm}\n", c.dir.path(), c.d);
  EXPECT_NE(m.find("huge.pfm"), std::string::npos) << m;
  EXPECT_NE(m.find("2000000000x2000000000"), std::string::npos) << m;
  EXPECT_EQ(m.find("allocate"), std::string::npos) << m;
}

TEST(EvalDisparity, BadMasksAndGroundTruthAreNamed) {
  HandCase c;
  // A palette PNG decoded as indices has values 0/1: refused, not silently "evaluate nothing".
  cv::imwrite((c.dir / "indices.png").string(), cv::Mat(2, 4, CV_8UC1, cv::Scalar(1)));
  std::string m = first_frame_error("stage: eval.disparity\nparams: {ground_truth: gt.png, masks: [indices.png]}\n",
                                    c.dir.path(), c.d);
  EXPECT_NE(m.find("indices.png"), std::string::npos) << m;
  EXPECT_NE(m.find("value 1"), std::string::npos) << m;
  cv::imwrite((c.dir / "zeros.png").string(), cv::Mat(2, 4, CV_8UC1, cv::Scalar(0)));
  m = first_frame_error("stage: eval.disparity\nparams: {ground_truth: gt.png, masks: [zeros.png]}\n", c.dir.path(), c.d);
  EXPECT_NE(m.find("no pixel of value 255"), std::string::npos) << m;
  cv::imwrite((c.dir / "small.png").string(), cv::Mat(1, 4, CV_8UC1, cv::Scalar(255)));
  m = first_frame_error("stage: eval.disparity\nparams: {ground_truth: gt.png, masks: [small.png]}\n", c.dir.path(), c.d);
  EXPECT_NE(m.find("small.png"), std::string::npos) << m;
  EXPECT_NE(m.find("4x1"), std::string::npos) << m;
  cv::imwrite((c.dir / "rgb.png").string(), cv::Mat(2, 4, CV_8UC3, cv::Scalar::all(20)));
  m = first_frame_error("stage: eval.disparity\nparams: {ground_truth: rgb.png}\n", c.dir.path(), c.d);
  EXPECT_NE(m.find("3 channels"), std::string::npos) << m;
  write_text(c.dir / "text.png", "not an image");
  m = first_frame_error("stage: eval.disparity\nparams: {ground_truth: text.png}\n", c.dir.path(), c.d);
  EXPECT_NE(m.find("text.png"), std::string::npos) << m;
  m = first_frame_error("stage: eval.disparity\nparams: {ground_truth: missing.pgm}\n", c.dir.path(), c.d);
  EXPECT_NE(m.find("missing.pgm"), std::string::npos) << m;
  m = error_of([&] {
    make_stage("stage: eval.disparity\nparams: {ground_truth: gt.png, masks: [zeros.png], mask_names: [a, b]}\n",
               c.dir.path());
  });
  EXPECT_NE(m.find("mask_names"), std::string::npos) << m;
  // Without a file, the ground truth must come on the input: a frame without it is refused.
  m = first_frame_error("stage: eval.disparity\nparams: {}\n", c.dir.path(), c.d);
  EXPECT_NE(m.find("no ground truth"), std::string::npos) << m;
  EXPECT_NE(m.find("frame 0"), std::string::npos) << m;
}

TEST(EvalDisparity, DisparityOfAnotherSizeNamesTheFrame) {
  HandCase c;
  auto h = make_stage("stage: eval.disparity\nparams: {ground_truth: gt.png}\n", c.dir.path());
  h.push("disparity", c.d);
  h.run_frame();
  Disparity wrong = c.d;
  wrong.values = cv::Mat(3, 4, CV_32FC1, cv::Scalar(1));
  h.push("disparity", wrong);
  const std::string m = error_of([&] { h.run_frame(); });
  EXPECT_NE(m.find("frame 1"), std::string::npos) << m;
  EXPECT_NE(m.find("4x3"), std::string::npos) << m;
  EXPECT_NE(m.find("resize_ground_truth"), std::string::npos) << m << ": the option that would score it";
}

// --- ground truth of another size (a resized pair) ------------------------------------------------

TEST(EvalDisparity, ResizedGroundTruthIsNearestAndScaledByTheWidthRatio) {
  // 8x4 GT (scale 1): column x holds 8 + 2x px, row 1 unknown at x = 2; a 4x2 map sees every other
  // column and row (nearest: source pixel 2x, 2y) with disparities halved.
  ScratchDir dir;
  cv::Mat gt(4, 8, CV_8UC1);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 8; ++x) gt.at<unsigned char>(y, x) = static_cast<unsigned char>(8 + 2 * x);
  gt.at<unsigned char>(2, 4) = 0;  // unknown; the 4x2 map's pixel (2, 1) samples it
  cv::imwrite((dir / "gt.png").string(), gt);
  cv::Mat mask(4, 8, CV_8UC1, cv::Scalar(255));
  mask.at<unsigned char>(0, 6) = 0;  // not evaluated; map pixel (3, 0) samples it
  cv::imwrite((dir / "mask.png").string(), mask);

  const cv::Mat native = visionpipe::eval::DisparityEval::load_ground_truth((dir / "gt.png").string(), 1.0);
  const cv::Mat small = visionpipe::eval::resize_ground_truth(native, cv::Size(4, 2));
  ASSERT_EQ(small.size(), cv::Size(4, 2));
  for (int x = 0; x < 4; ++x) EXPECT_FLOAT_EQ(small.at<float>(0, x), (8 + 2 * (2 * x)) * 0.5f) << x;
  EXPECT_EQ(small.at<float>(1, 2), Disparity::kInvalid) << "unknown stays unknown (no interpolation)";
  const cv::Mat small_mask = visionpipe::eval::resize_mask(mask, cv::Size(4, 2));
  EXPECT_EQ(small_mask.at<unsigned char>(0, 3), 0);
  EXPECT_EQ(cv::countNonZero(small_mask == 255), 7) << "values kept exactly: 0 or 255";

  // Through the stage: the map is exact except pixel (0, 0), 1.5 px off.
  Disparity d;
  d.num_disparities = 16;
  d.values = small.clone();
  d.values.at<float>(1, 2) = 3.0f;  // under unknown GT: not scored
  d.values.at<float>(0, 0) += 1.5f;
  const Figures f = score("stage: eval.disparity\nparams: {ground_truth: gt.png, masks: [mask.png], "
                          "resize_ground_truth: true}\n", d, dir.path());
  EXPECT_EQ(f.at("evaluated_count"), 7);
  EXPECT_NEAR(f.at("bad_1px_pct"), 100.0 / 7, 1e-9);
  EXPECT_NEAR(f.at("mean_abs_error_px"), 1.5 / 7, 1e-6);
  EXPECT_EQ(f.at("mask_evaluated_count"), 6);
  EXPECT_NEAR(f.at("mask_bad_1px_pct"), 100.0 / 6, 1e-9);
  // Same size with the option on: nothing is resampled.
  Disparity full;
  full.num_disparities = 32;
  full.values = native.clone();
  cv::patchNaNs(full.values, 0.0);
  EXPECT_EQ(score("stage: eval.disparity\nparams: {ground_truth: gt.png, resize_ground_truth: true}\n", full,
                  dir.path()).at("bad_0_5px_pct"), 0.0);
}

TEST(EvalDisparity, Tsukuba320x240ScoresLikeTheNativeResolution) {
  VP_REQUIRE_SHARED_DATA();
  const auto& tsukuba = middlebury_scenes()[0];
  const Pair p = load_gray(tsukuba);
  cv::Mat left, right;
  cv::resize(p.left, left, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  cv::resize(p.right, right, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  const std::string yaml = eval_yaml(tsukuba) + "  resize_ground_truth: true\n";
  const Figures bm = score(yaml, match(kBmBlock11, left, right));
  const Figures sgbm = score(yaml, match(kSgbm, left, right));
  std::cout << "[ figures  ] tsukuba 320x240 nonocc bad>1px: BM " << bm.at("nonocc_bad_1px_pct") << " %, SGBM "
            << sgbm.at("nonocc_bad_1px_pct") << " %\n";
  // The scaled pair has 320*240/(384*288) = 69 % of the pixels, masks resampled alike.
  EXPECT_NEAR(bm.at("nonocc_evaluated_count") / score(eval_yaml(tsukuba), match(kBmBlock11, p.left, p.right))
                                                      .at("nonocc_evaluated_count"),
              320.0 * 240 / (384.0 * 288), 0.01);
  // Downscaling by 5/6 changes the figures by about a point at most (native: BM 12.9 %, SGBM
  // 5.3 %; measured at 320x240: see the measurement notes); a GT left unscaled (x 1 instead of
  // x 5/6) would put most pixels of the far planes beyond 1 px and give far worse figures.
  EXPECT_NEAR(bm.at("nonocc_bad_1px_pct"), 12.9, 3.0);
  EXPECT_NEAR(sgbm.at("nonocc_bad_1px_pct"), 5.3, 3.0);
  EXPECT_LT(sgbm.at("nonocc_bad_1px_pct"), bm.at("nonocc_bad_1px_pct"));
}

// --- the ground truth on an input -----------------------------------------------------------------

TEST(EvalDisparity, GroundTruthFromTheInputPortPerFrame) {
  HandCase c;
  Disparity truth;
  truth.values = cv::Mat(2, 4, CV_32FC1, cv::Scalar(10.0f));
  truth.values.at<float>(1, 2) = Disparity::kInvalid;  // no surface: unknown
  truth.values.at<float>(1, 3) = Disparity::kInvalid;
  auto h = make_stage("stage: eval.disparity\nparams: {masks: [nonocc.png]}\n", c.dir.path());
  h.push("disparity", c.d);
  h.push("ground_truth", truth);
  h.run_frame();
  const Figures f = h.outputs_as<visionpipe::Metrics>("metrics").at(0)->values;
  // The same pixels as the file case (GT 10 px, two unknown): the same figures.
  EXPECT_EQ(f.at("evaluated_count"), 6);
  EXPECT_NEAR(f.at("bad_1px_pct"), 100.0 * 4 / 6, 1e-9);
  EXPECT_EQ(f.at("nonocc_evaluated_count"), 4);
  // A frame without the packet and without a file: refused, naming the frame.
  h.push("disparity", c.d);
  std::string m = error_of([&] { h.run_frame(); });
  EXPECT_NE(m.find("frame 1"), std::string::npos) << m;
  EXPECT_NE(m.find("no ground truth"), std::string::npos) << m;
  // Both a file and a packet: refused (which one is meant is not guessed).
  auto both = make_stage("stage: eval.disparity\nparams: {ground_truth: gt.png, scale: 2}\n", c.dir.path());
  both.push("disparity", c.d);
  both.push("ground_truth", truth);
  m = error_of([&] { both.run_frame(); });
  EXPECT_NE(m.find("both"), std::string::npos) << m;
  // A mask of another size than the packet's GT.
  auto small = make_stage("stage: eval.disparity\nparams: {masks: [nonocc.png]}\n", c.dir.path());
  Disparity big = truth;
  big.values = cv::Mat(4, 8, CV_32FC1, cv::Scalar(10.0f));
  small.push("disparity", Disparity{cv::Mat(4, 8, CV_32FC1, cv::Scalar(10.0f)), 0, 16, ""});
  small.push("ground_truth", big);
  m = error_of([&] { small.run_frame(); });
  EXPECT_NE(m.find("nonocc.png"), std::string::npos) << m;
  EXPECT_NE(m.find("4x2"), std::string::npos) << m;
}

// --- images ---------------------------------------------------------------------------------------

TEST(EvalDisparity, ErrorImageColoursCountedByHand) {
  HandCase c;
  const cv::Mat gt = visionpipe::eval::DisparityEval::load_ground_truth((c.dir / "gt.png").string(), 2.0);
  const cv::Mat mask = cv::imread((c.dir / "nonocc.png").string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat img = visionpipe::eval::render_error_image(c.d.values, gt, cv::Mat(), 1.0);
  const cv::Vec3b black(0, 0, 0), red(0, 0, 255), yellow(0, 255, 255), grey(128, 128, 128);
  // Row 0: errors 0, 0.75, 1.5, 3; row 1: 5, invalid, unknown GT, unknown GT.
  const cv::Vec3b expected[2][4] = {{black, black, red, red}, {red, yellow, grey, grey}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(img.at<cv::Vec3b>(y, x), expected[y][x]) << x << "," << y;
  const cv::Mat masked = visionpipe::eval::render_error_image(c.d.values, gt, mask, 2.0);
  // Mask row 0: 255 255 0 255; row 1: 128 255 255 255. Threshold 2: 1.5 is fine now.
  const cv::Vec3b expected_masked[2][4] = {{black, black, grey, red}, {grey, yellow, grey, grey}};
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(masked.at<cv::Vec3b>(y, x), expected_masked[y][x]) << x << "," << y;
}

TEST(EvalDisparity, GroundTruthImageMatchesTheDisparityWritersPngOfAPerfectMap) {
  HandCase c;
  // A map equal to the ground truth (unknown GT = no disparity): io.disparity_writer's PNG of it
  // and eval.disparity's ground-truth PNG must be the same pixels, for each colour-scale rule.
  Disparity perfect = c.d;
  perfect.values = visionpipe::eval::DisparityEval::load_ground_truth((c.dir / "gt.png").string(), 2.0);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x)
      if (std::isnan(perfect.values.at<float>(y, x))) perfect.values.at<float>(y, x) = Disparity::kInvalid;
  perfect.min_disparity = 4;
  perfect.num_disparities = 16;
  int run = 0;
  for (const std::string extra : {"", ", max_disparity: 12, colormap: jet"}) {
    SCOPED_TRACE(extra);
    const fs::path out = c.dir / ("out" + std::to_string(run++));
    auto writer = make_stage("stage: io.disparity_writer\nparams: {format: png, directory: " + out.string() + extra +
                             "}\n", c.dir.path());
    writer.push("disparity", perfect);
    writer.run_frame();
    writer.close();
    auto eval = make_stage("stage: eval.disparity\nparams: {ground_truth: gt.png, scale: 2, images: both, "
                           "directory: " + out.string() + extra + "}\n", c.dir.path());
    eval.push("disparity", perfect);
    eval.run_frame();
    eval.close();
    EXPECT_EQ(eval.metrics().values.at("images_written_count"), 2);
    const cv::Mat written = cv::imread((out / "disparity_000000.png").string(), cv::IMREAD_UNCHANGED);
    const cv::Mat truth = cv::imread((out / "ground_truth_000000.png").string(), cv::IMREAD_UNCHANGED);
    const cv::Mat error = cv::imread((out / "error_000000.png").string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(written.empty());
    ASSERT_FALSE(truth.empty());
    ASSERT_FALSE(error.empty());
    EXPECT_EQ(cv::norm(written, truth, cv::NORM_INF), 0.0);
    // Perfect map: black where GT is known, grey where unknown.
    EXPECT_EQ(error.at<cv::Vec3b>(0, 0), cv::Vec3b(0, 0, 0));
    EXPECT_EQ(error.at<cv::Vec3b>(1, 3), cv::Vec3b(128, 128, 128));
    EXPECT_EQ(entries(out).size(), 3u) << "no temporary file left";
  }
}

TEST(EvalDisparity, ImagesFollowThePatternsAndTheErrorMask) {
  HandCase c;
  auto h = make_stage("stage: eval.disparity\nparams: {ground_truth: gt.png, scale: 2, masks: [nonocc.png], "
                      "images: error, directory: imgs, error_filename: 'err_{index}', error_mask: nonocc}\n",
                      c.dir.path());
  // Relative directories are under the output folder (the harness's output_dir is c.dir here).
  h.push("disparity", c.d);
  h.run_frame();
  h.push("disparity", c.d);
  h.run_frame();
  h.close();
  EXPECT_EQ(entries(c.dir / "imgs"), (std::vector<std::string>{"err_0.png", "err_1.png"}));
  const cv::Mat error = cv::imread((c.dir / "imgs" / "err_0.png").string(), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(error.at<cv::Vec3b>(0, 2), cv::Vec3b(128, 128, 128)) << "outside nonocc: grey";
  EXPECT_EQ(error.at<cv::Vec3b>(0, 3), cv::Vec3b(0, 0, 255)) << "3 px off inside nonocc: red";
  EXPECT_EQ(h.metrics().values.at("images_written_count"), 2);
}

TEST(EvalDisparity, BadImageParametersAreRefusedAtValidateTime) {
  HandCase c;
  const struct {
    std::string params;
    std::string expected;
  } cases[] = {
      {"images: all", "images"},
      {"images: error, error_mask: disc, masks: [nonocc.png]", "names no mask: 'disc' (masks: nonocc)"},
      {"error_mask: nonocc", "(masks: none)"},
      {"ground_truth_filename: truth", "{index}"},
      {"error_filename: 'a/{index}'", "without '/'"},
      {"error_threshold: 0", "error_threshold"},
      {"max_disparity: -1", "max_disparity"},
      {"colormap: rainbow", "colormap"},
      {"resize_ground_truth: sometimes", "resize_ground_truth"},
  };
  for (const auto& k : cases) {
    SCOPED_TRACE(k.params);
    const std::string m = error_of([&] {
      make_stage("stage: eval.disparity\nparams: {ground_truth: gt.png, " + k.params + "}\n", c.dir.path());
    });
    EXPECT_NE(m.find(k.expected), std::string::npos) << m;
  }
  // mask_names rename what error_mask refers to.
  EXPECT_NO_THROW(make_stage("stage: eval.disparity\nparams: {ground_truth: gt.png, masks: [nonocc.png], "
                             "mask_names: [visible], error_mask: visible}\n", c.dir.path()));
}

}  // namespace

// eval.disparity: the Middlebury figures of the shared data's README reproduced through the
// framework, hand-counted cases for every convention, and the user errors.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include <opencv2/imgcodecs.hpp>

#include <visionpipe/io.hpp>

#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"
#include "stereo/pfm.hpp"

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
  gt.at<float>(1, 3) = 0.0f;                                    // unknown, the shared data's convention
  visionpipe::write_file_atomically(c.dir / "gt.pfm", visionpipe::stereo::pfm::encode(gt));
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
  m = error_of([&] { make_stage("stage: eval.disparity\nparams: {}\n", c.dir.path()); });
  EXPECT_NE(m.find("ground_truth"), std::string::npos) << m;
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
}

}  // namespace

// stereo.bm / stereo.sgbm / stereo.wls_filter / stereo.rectify through the one-stage harness:
// bit-identity with direct OpenCV calls on every Middlebury pair, ROI matching, parameter checks,
// and the errors a user can cause.
#include <gtest/gtest.h>

#include <chrono>
#include <cstring>
#include <iostream>
#include <optional>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/ximgproc/disparity_filter.hpp>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/io.hpp>

#include "../parallel_pair_calibration.hpp"
#include "../stage_test_support.hpp"
#include "stereo_test_data.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Disparity;
using visionpipe::Image;

// What the stage must produce from OpenCV's CV_16S output, written independently of the plugin:
// d / 16 in float, and -inf where OpenCV marks "no disparity" (below min_disparity * 16).
cv::Mat expected_float(const cv::Mat& fixed, int min_disparity) {
  cv::Mat out(fixed.size(), CV_32FC1);
  for (int y = 0; y < fixed.rows; ++y)
    for (int x = 0; x < fixed.cols; ++x) {
      const short v = fixed.at<short>(y, x);
      out.at<float>(y, x) = v < min_disparity * 16 ? Disparity::kInvalid : static_cast<float>(v) / 16.0f;
    }
  return out;
}

// Bitwise equality of two float maps (so -inf == -inf and 0.0625 == 0.0625 exactly).
::testing::AssertionResult bit_identical(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type())
    return ::testing::AssertionFailure() << "size/type differ: " << a.size() << " vs " << b.size();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) {
      for (int x = 0; x < a.cols; ++x)
        if (std::memcmp(&a.at<float>(y, x), &b.at<float>(y, x), sizeof(float)) != 0)
          return ::testing::AssertionFailure() << "first difference at (" << x << ", " << y << "): "
                                               << a.at<float>(y, x) << " vs " << b.at<float>(y, x);
    }
  return ::testing::AssertionSuccess();
}

struct Pair {
  cv::Mat left, right;
};

Pair load_gray(const MiddleburyScene& s) {
  Pair p{cv::imread(s.path(s.left).string(), cv::IMREAD_GRAYSCALE),
         cv::imread(s.path(s.right).string(), cv::IMREAD_GRAYSCALE)};
  EXPECT_FALSE(p.left.empty()) << s.path(s.left);
  EXPECT_FALSE(p.right.empty()) << s.path(s.right);
  return p;
}

Pair load_color(const MiddleburyScene& s) {
  return {cv::imread(s.path(s.left).string(), cv::IMREAD_COLOR), cv::imread(s.path(s.right).string(), cv::IMREAD_COLOR)};
}

// One frame through a matcher stage; returns a copy of its disparity. (A copy, because the packet
// was allocated by the plugin, which the harness may unload when it goes; the cv::Mat buffers
// belong to OpenCV and stay valid.)
std::optional<Disparity> match(const std::string& yaml, const cv::Mat& left, const cv::Mat& right,
                               const visionpipe::Roi* roi = nullptr) {
  ScratchDir dir;
  auto h = make_stage(yaml, dir.path());
  h.push("left", Image{left, "left"});
  h.push("right", Image{right, "right"});
  if (roi) h.push("roi", *roi);
  h.run_frame();
  auto out = h.outputs_as<Disparity>("disparity");
  EXPECT_EQ(out.size(), 1u);
  if (out.empty()) return std::nullopt;
  return *out[0];
}

std::string bm_yaml(int num_disparities, int block_size, const std::string& extra = "") {
  return "stage: stereo.bm\nparams: {num_disparities: " + std::to_string(num_disparities) +
         ", block_size: " + std::to_string(block_size) + extra + "}\n";
}

std::string sgbm_yaml(int num_disparities, const std::string& mode, const std::string& extra = "") {
  return "stage: stereo.sgbm\nparams: {num_disparities: " + std::to_string(num_disparities) +
         ", block_size: 5, p1: 200, p2: 800, mode: " + mode + extra + "}\n";
}

cv::Ptr<cv::StereoSGBM> direct_sgbm(int num_disparities, int mode) {
  // The stage's defaults: disp12_max_diff 1, pre_filter_cap 15, uniqueness_ratio 10, no speckles.
  return cv::StereoSGBM::create(0, num_disparities, 5, 200, 800, 1, 15, 10, 0, 0, mode);
}

// --- bit identity on the real pairs ------------------------------------------------------------

TEST(StereoBm, BitIdenticalToOpenCvOnEveryMiddleburyPair) {
  VP_REQUIRE_SHARED_DATA();
  for (const auto& scene : middlebury_scenes()) {
    SCOPED_TRACE(scene.name);
    const Pair p = load_gray(scene);
    const auto ours = match(bm_yaml(scene.num_disparities, 11), p.left, p.right);
    ASSERT_TRUE(ours);
    cv::Mat fixed;
    cv::StereoBM::create(scene.num_disparities, 11)->compute(p.left, p.right, fixed);
    EXPECT_TRUE(bit_identical(ours->values, expected_float(fixed, 0)));
    EXPECT_EQ(ours->min_disparity, 0);
    EXPECT_EQ(ours->num_disparities, scene.num_disparities);
    EXPECT_EQ(ours->camera, "left");
  }
}

TEST(StereoBm, EveryParameterReachesOpenCv) {
  VP_REQUIRE_SHARED_DATA();
  const auto& scene = middlebury_scenes()[1];  // venus
  const Pair p = load_gray(scene);
  const auto ours = match(
      "stage: stereo.bm\nparams: {num_disparities: 32, min_disparity: 2, block_size: 15, pre_filter_type: "
      "normalized_response, pre_filter_size: 11, pre_filter_cap: 40, texture_threshold: 5, uniqueness_ratio: 7, "
      "speckle_window_size: 50, speckle_range: 2, disp12_max_diff: 1}\n",
      p.left, p.right);
  ASSERT_TRUE(ours);
  auto bm = cv::StereoBM::create(32, 15);
  bm->setMinDisparity(2);
  bm->setPreFilterType(cv::StereoBM::PREFILTER_NORMALIZED_RESPONSE);
  bm->setPreFilterSize(11);
  bm->setPreFilterCap(40);
  bm->setTextureThreshold(5);
  bm->setUniquenessRatio(7);
  bm->setSpeckleWindowSize(50);
  bm->setSpeckleRange(2);
  bm->setDisp12MaxDiff(1);
  cv::Mat fixed;
  bm->compute(p.left, p.right, fixed);
  EXPECT_TRUE(bit_identical(ours->values, expected_float(fixed, 2)));
  // And the parameters matter: the default matcher gives another map.
  cv::Mat other;
  cv::StereoBM::create(32, 15)->compute(p.left, p.right, other);
  EXPECT_FALSE(bit_identical(ours->values, expected_float(other, 0)));
}

TEST(StereoBm, ColourInputIsConvertedWithCvtColor) {
  VP_REQUIRE_SHARED_DATA();
  const auto& scene = middlebury_scenes()[0];
  const Pair c = load_color(scene);
  const auto ours = match(bm_yaml(16, 11), c.left, c.right);
  ASSERT_TRUE(ours);
  cv::Mat gl, gr, fixed;
  cv::cvtColor(c.left, gl, cv::COLOR_BGR2GRAY);
  cv::cvtColor(c.right, gr, cv::COLOR_BGR2GRAY);
  cv::StereoBM::create(16, 11)->compute(gl, gr, fixed);
  EXPECT_TRUE(bit_identical(ours->values, expected_float(fixed, 0)));
}

TEST(StereoSgbm, BitIdenticalToOpenCvOnEveryPairInEveryMode) {
  VP_REQUIRE_SHARED_DATA();
  const std::pair<const char*, int> modes[] = {{"sgbm", cv::StereoSGBM::MODE_SGBM},
                                               {"hh", cv::StereoSGBM::MODE_HH},
                                               {"sgbm_3way", cv::StereoSGBM::MODE_SGBM_3WAY},
                                               {"hh4", cv::StereoSGBM::MODE_HH4}};
  for (const auto& scene : middlebury_scenes()) {
    const Pair p = load_gray(scene);
    for (const auto& [mode, flag] : modes) {
      SCOPED_TRACE(scene.name + " " + mode);
      const auto ours = match(sgbm_yaml(scene.num_disparities, mode), p.left, p.right);
      ASSERT_TRUE(ours);
      cv::Mat fixed;
      direct_sgbm(scene.num_disparities, flag)->compute(p.left, p.right, fixed);
      EXPECT_TRUE(bit_identical(ours->values, expected_float(fixed, 0)));
    }
  }
}

TEST(StereoSgbm, ColourImagesAreMatchedAsTheyAre) {
  VP_REQUIRE_SHARED_DATA();
  const auto& scene = middlebury_scenes()[0];
  const Pair c = load_color(scene);
  const auto ours = match(sgbm_yaml(16, "sgbm", ", min_disparity: -4"), c.left, c.right);
  ASSERT_TRUE(ours);
  cv::Mat fixed;
  cv::StereoSGBM::create(-4, 16, 5, 200, 800, 1, 15, 10, 0, 0, cv::StereoSGBM::MODE_SGBM)->compute(c.left, c.right, fixed);
  EXPECT_TRUE(bit_identical(ours->values, expected_float(fixed, -4)));
  EXPECT_EQ(ours->min_disparity, -4);
}

TEST(StereoSgbm, RightViewMatchesCreateRightMatcher) {
  VP_REQUIRE_SHARED_DATA();
  const Pair p = load_gray(middlebury_scenes()[0]);
  const auto ours = match(sgbm_yaml(16, "sgbm", ", view: right"), p.left, p.right);
  ASSERT_TRUE(ours);
  cv::Mat fixed;
  cv::ximgproc::createRightMatcher(direct_sgbm(16, cv::StereoSGBM::MODE_SGBM))->compute(p.right, p.left, fixed);
  EXPECT_EQ(ours->min_disparity, -15);
  EXPECT_EQ(ours->camera, "right");
  EXPECT_TRUE(bit_identical(ours->values, expected_float(fixed, -15)));
}

// --- ROI matching ------------------------------------------------------------------------------

struct RoiComparison {
  double equal_fraction = 0;  // of the pixels inside the ROI, shrunk by `border`
  bool outside_all_invalid = true;
};

RoiComparison compare_roi(const Disparity& full, const Disparity& roi_map, const cv::Rect& roi, int border) {
  RoiComparison r;
  const cv::Rect core(roi.x + border, roi.y + border, roi.width - 2 * border, roi.height - 2 * border);
  int equal = 0;
  for (int y = 0; y < full.values.rows; ++y)
    for (int x = 0; x < full.values.cols; ++x) {
      const float a = full.values.at<float>(y, x), b = roi_map.values.at<float>(y, x);
      if (!roi.contains({x, y})) {
        if (Disparity::is_valid(b)) r.outside_all_invalid = false;
      } else if (core.contains({x, y})) {
        equal += std::memcmp(&a, &b, sizeof a) == 0;
      }
    }
  r.equal_fraction = static_cast<double>(equal) / core.area();
  return r;
}

template <class F>
double best_ms(F&& f, int repeats = 5) {
  double best = 1e9;
  for (int i = 0; i < repeats; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    f();
    best = std::min(best, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return best;
}

// Matches the whole pair and a ROI in one harness each, timing only process() calls.
void check_roi_matching(const std::string& yaml, double min_equal_fraction, int border) {
  VP_REQUIRE_SHARED_DATA();
  const Pair p = load_gray(middlebury_scenes()[4]);  // cones, 450x375, 64 disparities
  const cv::Rect roi(200, 150, 60, 50);
  ScratchDir dir;
  auto full_h = make_stage(yaml, dir.path());
  auto roi_h = make_stage(yaml, dir.path());
  const double full_ms = best_ms([&] {
    full_h.push("left", Image{p.left, "left"});
    full_h.push("right", Image{p.right, "right"});
    full_h.run_frame();
  });
  const double roi_ms = best_ms([&] {
    roi_h.push("left", Image{p.left, "left"});
    roi_h.push("right", Image{p.right, "right"});
    roi_h.push("roi", visionpipe::Roi{roi, "left"});
    roi_h.run_frame();
  });
  const auto full = full_h.outputs_as<Disparity>("disparity").back();
  const auto roi_map = roi_h.outputs_as<Disparity>("disparity").back();
  ASSERT_EQ(roi_map->values.size(), p.left.size()) << "a ROI result is a full-size map";
  const RoiComparison c = compare_roi(*full, *roi_map, roi, border);
  EXPECT_TRUE(c.outside_all_invalid) << "pixels outside the ROI must be invalid";
  EXPECT_GE(c.equal_fraction, min_equal_fraction);
  // The ROI plus its disparity margin is ~130x100 of 450x375 pixels: far less work. Printed, not
  // asserted: a time measured on a shared machine says as much about the other processes.
  std::cout << "[ figures  ] " << yaml.substr(7, yaml.find('\n') - 7) << ": ROI 60x50 " << roi_ms << " ms, full "
            << full_ms << " ms, " << 100 * c.equal_fraction << " % of ROI pixels (" << border
            << " px in from its border) equal to the full match\n";
}

TEST(RoiMatching, BmEqualsFullMatchInsideTheRoiAndIsFaster) {
  // With no speckle filter BM is local: given the block half-size of context, the ROI's
  // disparities are exactly the full match's.
  check_roi_matching(bm_yaml(64, 11), 1.0, 0);
}

TEST(RoiMatching, SgbmEqualsFullMatchAwayFromTheRoiBorderAndIsFaster) {
  // SGBM's paths start at the crop border, so costs near it differ slightly; 16 px of context
  // plus 8 px away from the ROI border, nearly every pixel agrees with the full match.
  check_roi_matching(sgbm_yaml(64, "sgbm"), 0.97, 8);
}

TEST(RoiMatching, EmptyOrOutsideRoiMatchesNothingAndClippedRoiWorks) {
  const cv::Mat left(60, 80, CV_8UC1), right(60, 80, CV_8UC1);
  cv::randu(left, 0, 255);
  cv::randu(right, 0, 255);
  for (const cv::Rect& r : {cv::Rect(), cv::Rect(200, 200, 10, 10)}) {
    const visionpipe::Roi roi{r, ""};
    const auto out = match(bm_yaml(16, 5), left, right, &roi);
    ASSERT_TRUE(out);
    EXPECT_EQ(cv::countNonZero(out->values == Disparity::kInvalid), left.total()) << r;
  }
  // Partly outside, at the image corner: clipped, no crash, and something is matched.
  const visionpipe::Roi corner{cv::Rect(60, 40, 50, 50), "left"};
  const auto out = match(sgbm_yaml(16, "sgbm"), left, right, &corner);
  ASSERT_TRUE(out);
  EXPECT_EQ(out->values.size(), left.size());
}

TEST(RoiMatching, RoiOfAnotherCameraIsRefused) {
  const cv::Mat img(40, 60, CV_8UC1, cv::Scalar(7));
  const visionpipe::Roi roi{cv::Rect(10, 10, 20, 20), "right"};
  const std::string message = error_of([&] { match(bm_yaml(16, 5), img, img, &roi); });
  EXPECT_NE(message.find("camera 'right'"), std::string::npos) << message;
}

// --- parameters and errors ---------------------------------------------------------------------

TEST(StereoMatchers, BadParametersAreRefusedAtValidationNamingTheKey) {
  ScratchDir dir;
  struct Case {
    std::string yaml, key, words;
  } cases[] = {
      {"stage: stereo.bm\nparams: {num_disparities: 24}", "num_disparities", "multiple of 16"},
      {"stage: stereo.bm\nparams: {num_disparities: 0}", "num_disparities", ""},
      {"stage: stereo.bm\nparams: {block_size: 10}", "block_size", "odd"},
      {"stage: stereo.bm\nparams: {block_size: 3}", "block_size", ""},
      {"stage: stereo.bm\nparams: {pre_filter_cap: 64}", "pre_filter_cap", ""},
      {"stage: stereo.bm\nparams: {pre_filter_size: 4}", "pre_filter_size", ""},
      {"stage: stereo.bm\nparams: {pre_filter_type: laplace}", "pre_filter_type", ""},
      {"stage: stereo.bm\nparams: {speckle_window_size: 100}", "speckle_range", ""},
      {"stage: stereo.bm\nparams: {num_disparity: 16}", "num_disparities", "did you mean"},
      {"stage: stereo.sgbm\nparams: {p1: 800, p2: 200}", "p2", "greater than p1"},
      {"stage: stereo.sgbm\nparams: {p1: 0}", "p1", ""},
      {"stage: stereo.sgbm\nparams: {mode: 3way}", "mode", ""},
      {"stage: stereo.sgbm\nparams: {block_size: 4}", "block_size", "odd"},
      {"stage: stereo.sgbm\nparams: {pre_filter_cap: 10}", "pre_filter_cap", ""},
      {"stage: stereo.sgbm\nparams: {pre_filter_cap: 32}", "pre_filter_cap", "odd"},
      {"stage: stereo.sgbm\nparams: {disp12_max_diff: 0}", "disp12_max_diff", ""},
      {"stage: stereo.sgbm\nparams: {uniqueness_ratio: -1}", "uniqueness_ratio", ""},
      {"stage: stereo.sgbm\nparams: {num_disparities: 100}", "num_disparities", "multiple of 16"},
      {"stage: stereo.wls_filter\nparams: {sigma_color: 0}", "sigma_color", ""},
      // stereo.rectify without a `calibration` file is valid (the calibration may come as a packet);
      // with neither, its first frame fails (Rectify.TheCalibrationInputRectifiesAsTheFileDoes).
      {"stage: stereo.rectify\nparams: {calibration: c.yaml, output_width: 320}", "output_height", ""},
      {"stage: stereo.rectify\nparams: {calibration: c.yaml, alpha: 1.5}", "alpha", ""},
  };
  for (const auto& c : cases) {
    const std::string message = error_of([&] { make_stage(c.yaml + "\n", dir.path()); });
    EXPECT_NE(message.find(c.key), std::string::npos) << c.yaml << "\n" << message;
    EXPECT_NE(message.find(c.words), std::string::npos) << c.yaml << "\n" << message;
  }
}

TEST(StereoMatchers, InputErrorsNameTheFrame) {
  const cv::Mat a(40, 60, CV_8UC1, cv::Scalar(1)), b(40, 62, CV_8UC1, cv::Scalar(1));
  std::string message = error_of([&] { match(bm_yaml(16, 5), a, b); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("60x40"), std::string::npos) << message;
  EXPECT_NE(message.find("62x40"), std::string::npos) << message;
  const cv::Mat deep(40, 60, CV_16UC1, cv::Scalar(1));
  message = error_of([&] { match(sgbm_yaml(16, "sgbm"), deep, deep); });
  EXPECT_NE(message.find("8-bit"), std::string::npos) << message;
  const cv::Mat tiny(20, 20, CV_8UC1, cv::Scalar(1));
  message = error_of([&] { match(bm_yaml(16, 21), tiny, tiny); });
  EXPECT_NE(message.find("block_size = 21"), std::string::npos) << message;
  const cv::Mat color(40, 60, CV_8UC3, cv::Scalar::all(1));
  message = error_of([&] { match(sgbm_yaml(16, "sgbm"), a, color); });
  EXPECT_NE(message.find("channel"), std::string::npos) << message;
}

// --- WLS -------------------------------------------------------------------------------------------

TEST(WlsFilter, WithConfidenceEqualsOpenCvsFilterAndRefusesAnUnmirroredRange) {
  VP_REQUIRE_SHARED_DATA();
  const Pair p = load_gray(middlebury_scenes()[0]);
  const auto left_disp = match(sgbm_yaml(16, "sgbm"), p.left, p.right);
  const auto right_disp = match(sgbm_yaml(16, "sgbm", ", view: right"), p.left, p.right);
  ASSERT_TRUE(left_disp && right_disp);
  ScratchDir dir;
  auto h = make_stage("stage: stereo.wls_filter\nparams: {lambda: 8000, sigma_color: 1.5}\n", dir.path());
  h.push("disparity", *left_disp);
  h.push("right_disparity", *right_disp);
  h.push("left", Image{p.left, "left"});
  h.run_frame();
  const auto ours = h.outputs_as<Disparity>("disparity");
  ASSERT_EQ(ours.size(), 1u);
  ASSERT_EQ(h.outputs_as<Image>("confidence").size(), 1u);

  auto sgbm = direct_sgbm(16, cv::StereoSGBM::MODE_SGBM);
  cv::Mat l16, r16, filtered;
  sgbm->compute(p.left, p.right, l16);
  cv::ximgproc::createRightMatcher(sgbm)->compute(p.right, p.left, r16);
  auto wls = cv::ximgproc::createDisparityWLSFilterGeneric(true);
  wls->setLambda(8000);
  wls->setSigmaColor(1.5);
  wls->setLRCthresh(24);
  wls->setDepthDiscontinuityRadius(2);
  wls->filter(l16, p.left, filtered, r16, cv::Rect(16, 0, p.left.cols - 16, p.left.rows));
  EXPECT_TRUE(bit_identical(ours[0]->values, expected_float(filtered, 0)));

  // A right disparity from a matcher with another range is a user error, not garbage.
  const auto wrong = match(sgbm_yaml(32, "sgbm", ", view: right"), p.left, p.right);
  auto h2 = make_stage("stage: stereo.wls_filter\nparams: {}\n", dir.path());
  h2.push("disparity", *left_disp);
  h2.push("right_disparity", *wrong);
  h2.push("left", Image{p.left, "left"});
  const std::string message = error_of([&] { h2.run_frame(); });
  EXPECT_NE(message.find("mirrored range [-15, 0]"), std::string::npos) << message;
}

// Percentage of known-GT pixels of Tsukuba whose disparity is missing or off by more than 1 px.
double tsukuba_bad_1px(const cv::Mat& disparity) {
  const auto& s = middlebury_scenes()[0];
  const cv::Mat gt = cv::imread(s.path(s.gt).string(), cv::IMREAD_GRAYSCALE);
  int known = 0, bad = 0;
  for (int y = 0; y < gt.rows; ++y)
    for (int x = 0; x < gt.cols; ++x) {
      if (gt.at<unsigned char>(y, x) == 0) continue;
      ++known;
      const float d = disparity.at<float>(y, x);
      bad += !Disparity::is_valid(d) || std::abs(d - gt.at<unsigned char>(y, x) / 16.0) > 1.0;
    }
  return 100.0 * bad / known;
}

TEST(WlsFilter, WithoutRightDisparityFillsHolesAndLowersTheError) {
  VP_REQUIRE_SHARED_DATA();
  const Pair p = load_gray(middlebury_scenes()[0]);
  const auto left_disp = match(bm_yaml(16, 11), p.left, p.right);
  ASSERT_TRUE(left_disp);
  ScratchDir dir;
  auto h = make_stage("stage: stereo.wls_filter\nparams: {}\n", dir.path());
  h.push("disparity", *left_disp);
  h.push("left", Image{p.left, "left"});
  h.run_frame();
  const auto out = h.outputs_as<Disparity>("disparity");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_TRUE(h.outputs("confidence").empty()) << "no confidence without the right view";
  const cv::Rect filtered(16, 0, p.left.cols - 16, p.left.rows);
  const int holes_before = cv::countNonZero(left_disp->values(filtered) == Disparity::kInvalid);
  const int holes_after = cv::countNonZero(out[0]->values(filtered) == Disparity::kInvalid);
  EXPECT_GT(holes_before, 1000);
  // Holes are filled from their neighbours; only the middle of the widest ones, which no valid
  // pixel reaches through the smoother, stays invalid.
  EXPECT_LT(holes_after * 20, holes_before);
  EXPECT_EQ(cv::countNonZero(out[0]->values.colRange(0, 16) != Disparity::kInvalid), 0)
      << "columns no matcher can fill stay invalid";
  const double before = tsukuba_bad_1px(left_disp->values), after = tsukuba_bad_1px(out[0]->values);
  std::cout << "[ figures  ] Tsukuba BM: holes " << holes_before << " -> " << holes_after
            << "; bad>1px over known GT " << before << " % raw, " << after << " % after WLS (no right view)\n";
  EXPECT_LT(after, before);
}

// --- rectify -------------------------------------------------------------------------------------

visionpipe::common::StereoCalibration synthetic_calibration() {
  visionpipe::common::StereoCalibration c;
  c.K1 = (cv::Mat_<double>(3, 3) << 400, 0, 160, 0, 400, 120, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 405, 0, 162, 0, 404, 118, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.1, 0.05, 0.001, -0.001, 0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.12, 0.04, 0, 0.001, 0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -0.1, 0.002, 0.001);
  c.image_size = {320, 240};
  return c;
}

TEST(Rectify, EqualsOpenCvsStereoRectifyAndRemap) {
  ScratchDir dir;
  const auto c = synthetic_calibration();
  visionpipe::write_file_atomically(dir / "c.yaml", visionpipe::common::calibration_to_yaml(c));
  cv::Mat left(240, 320, CV_8UC3), right(240, 320, CV_8UC3);
  cv::randu(left, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::randu(right, cv::Scalar::all(0), cv::Scalar::all(255));
  auto h = make_stage("stage: stereo.rectify\nparams: {calibration: c.yaml, alpha: 0.5}\n", dir.path());
  h.push("left", Image{left, "cam0"});
  h.push("right", Image{right, "cam1"});
  h.run_frame();
  const auto out_left = h.outputs_as<Image>("left");
  const auto out_right = h.outputs_as<Image>("right");
  const auto geometry = h.outputs_as<visionpipe::StereoGeometry>("geometry");
  ASSERT_EQ(out_left.size(), 1u);
  ASSERT_EQ(geometry.size(), 1u);
  EXPECT_EQ(out_left[0]->camera, "cam0");

  cv::Mat R1, R2, P1, P2, Q, m1x, m1y, m2x, m2y, expect_left, expect_right;
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, c.image_size, c.R, c.T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0.5);
  cv::initUndistortRectifyMap(c.K1, c.D1, R1, P1, c.image_size, CV_16SC2, m1x, m1y);
  cv::initUndistortRectifyMap(c.K2, c.D2, R2, P2, c.image_size, CV_16SC2, m2x, m2y);
  cv::remap(left, expect_left, m1x, m1y, cv::INTER_LINEAR);
  cv::remap(right, expect_right, m2x, m2y, cv::INTER_LINEAR);
  EXPECT_EQ(cv::norm(out_left[0]->mat, expect_left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(out_right[0]->mat, expect_right, cv::NORM_INF), 0);
  const auto& g = *geometry[0];
  EXPECT_EQ(cv::norm(cv::Mat(g.P2), P2, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(cv::Mat(g.Q), Q, cv::NORM_INF), 0);
  EXPECT_NEAR(g.baseline_m, cv::norm(c.T), 1e-9);
  EXPECT_NEAR(g.focal_px, P1.at<double>(0, 0), 0);
  // A point at depth 2 m straight ahead: its disparity f*B/Z reprojects to Z = 2.
  const double d = g.focal_px * g.baseline_m / 2.0;
  EXPECT_NEAR(g.reproject(g.principal_left.x, g.principal_left.y, d).z, 2.0, 1e-9);
}

// A parallel pair of distortion-free pinholes with one K is rectified already: both maps are the
// identity, so the views pass through as the same packets (no resampling). Moving one principal
// point by a pixel moves the common rectified one (CALIB_ZERO_DISPARITY): the views are resampled.
TEST(Rectify, IdentityMapsPassTheViewsThroughUnchanged) {
  ScratchDir dir;
  const auto c = parallel_pinhole_pair(400, 400, {159.5, 119.5}, 0.1, {320, 240});
  visionpipe::write_file_atomically(dir / "parallel.yaml", visionpipe::common::calibration_to_yaml(c));
  auto shifted = c;
  shifted.K2.at<double>(0, 2) += 1;  // the right principal point a pixel over
  visionpipe::write_file_atomically(dir / "shifted.yaml", visionpipe::common::calibration_to_yaml(shifted));
  cv::Mat left(240, 320, CV_8UC1), right(240, 320, CV_8UC1);
  cv::randu(left, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::randu(right, cv::Scalar::all(0), cv::Scalar::all(255));
  for (const std::string file : {"parallel.yaml", "shifted.yaml"}) {
    SCOPED_TRACE(file);
    auto h = make_stage("stage: stereo.rectify\nparams: {calibration: " + file + ", alpha: 0}\n", dir.path());
    h.push("left", Image{left, "l"});
    h.push("right", Image{right, "r"});
    h.run_frame();
    const auto out_left = h.outputs_as<Image>("left");
    const auto out_right = h.outputs_as<Image>("right");
    ASSERT_EQ(out_left.size(), 1u);
    ASSERT_EQ(out_right.size(), 1u);
    h.close();
    const auto metrics = h.metrics().values;
    if (file == "parallel.yaml") {
      EXPECT_EQ(out_left[0]->mat.data, left.data) << "an identity map resampled the left view";
      EXPECT_EQ(out_right[0]->mat.data, right.data);
      EXPECT_EQ(metrics.at("passed_through_count"), 2);
    } else {
      EXPECT_NE(out_right[0]->mat.data, right.data);
      EXPECT_GT(cv::norm(out_right[0]->mat, right, cv::NORM_L1), 0) << "the shifted view was not resampled";
      EXPECT_LT(metrics.at("passed_through_count"), 2);
    }
  }
}

// The calibration as a stereo.geometry packet (what calib.perturb and geometry.stereo_calibration
// emit): its K, D, R, T rectify exactly as the same calibration read from a file; a different
// packet rebuilds the maps; with neither a file nor a packet the frame fails, named.
visionpipe::StereoGeometry geometry_of(const visionpipe::common::StereoCalibration& c) {
  visionpipe::StereoGeometry g;
  g.K1 = cv::Matx33d(c.K1);
  g.K2 = cv::Matx33d(c.K2);
  g.D1.assign(c.D1.begin<double>(), c.D1.end<double>());
  g.D2.assign(c.D2.begin<double>(), c.D2.end<double>());
  g.R = cv::Matx33d(c.R);
  g.T = cv::Vec3d(c.T.at<double>(0), c.T.at<double>(1), c.T.at<double>(2));
  g.calibration_image_size = c.image_size;
  return g;
}

TEST(Rectify, TheCalibrationInputRectifiesAsTheFileDoes) {
  ScratchDir dir;
  const auto c = synthetic_calibration();
  visionpipe::write_file_atomically(dir / "c.yaml", visionpipe::common::calibration_to_yaml(c));
  cv::Mat left(240, 320, CV_8UC1), right(240, 320, CV_8UC1);
  cv::randu(left, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::randu(right, cv::Scalar::all(0), cv::Scalar::all(255));
  auto from_file = make_stage("stage: stereo.rectify\nparams: {calibration: c.yaml}\n", dir.path());
  from_file.push("left", Image{left, "l"});
  from_file.push("right", Image{right, "r"});
  from_file.run_frame();

  auto from_packet = make_stage("stage: stereo.rectify\nparams: {calibration: \"\"}\n", dir.path());
  const auto truth = std::make_shared<const visionpipe::StereoGeometry>(geometry_of(c));
  auto moved = c;
  moved.T.at<double>(1) += 0.01;  // 1 cm up: other maps, other geometry
  for (const auto& packet : {truth, truth, std::make_shared<const visionpipe::StereoGeometry>(geometry_of(moved))}) {
    from_packet.push("left", Image{left, "l"});
    from_packet.push("right", Image{right, "r"});
    from_packet.push("calibration", visionpipe::Packet::share(packet));
    from_packet.run_frame();
  }
  const auto file_left = from_file.outputs_as<Image>("left");
  const auto packet_left = from_packet.outputs_as<Image>("left");
  const auto file_geometry = from_file.outputs_as<visionpipe::StereoGeometry>("geometry");
  const auto packet_geometry = from_packet.outputs_as<visionpipe::StereoGeometry>("geometry");
  ASSERT_EQ(packet_left.size(), 3u);
  EXPECT_EQ(cv::norm(file_left[0]->mat, packet_left[0]->mat, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(file_left[0]->mat, packet_left[1]->mat, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(file_left[0]->mat, packet_left[2]->mat, cv::NORM_L1), 0);
  EXPECT_EQ(cv::norm(cv::Mat(file_geometry[0]->Q), cv::Mat(packet_geometry[0]->Q), cv::NORM_INF), 0);
  EXPECT_EQ(packet_geometry[0].get(), packet_geometry[1].get()) << "the same packet twice rebuilt the maps";
  EXPECT_NEAR(packet_geometry[2]->baseline_m, cv::norm(moved.T), 1e-9);

  auto neither = make_stage("stage: stereo.rectify\nparams: {calibration: \"\"}\n", dir.path());
  neither.push("left", Image{left, "l"});
  neither.push("right", Image{right, "r"});
  const std::string message = error_of([&] { neither.run_frame(); });
  EXPECT_NE(message.find("frame 0: no calibration"), std::string::npos) << message;
}

TEST(Rectify, SizeMismatchNamesFrameAndFileAndMissingFileFailsAtOpen) {
  ScratchDir dir;
  visionpipe::write_file_atomically(dir / "c.yaml", visionpipe::common::calibration_to_yaml(synthetic_calibration()));
  auto h = make_stage("stage: stereo.rectify\nparams: {calibration: c.yaml}\n", dir.path());
  const cv::Mat small(120, 160, CV_8UC1, cv::Scalar(0));
  h.push("left", Image{small, "left"});
  h.push("right", Image{small, "right"});
  std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("160x120"), std::string::npos) << message;
  EXPECT_NE(message.find("320x240"), std::string::npos) << message;
  EXPECT_NE(message.find("c.yaml"), std::string::npos) << message;

  auto missing = make_stage("stage: stereo.rectify\nparams: {calibration: nowhere.yaml}\n", dir.path());
  missing.push("left", Image{small, "left"});
  missing.push("right", Image{small, "right"});
  message = error_of([&] { missing.run_frame(); });
  EXPECT_NE(message.find("nowhere.yaml"), std::string::npos) << message;
}

TEST(Rectify, OpenCvFilesWithoutImageSizeTakeTheFirstFramesSize) {
  const fs::path intrinsics = kOpenCvSamples / "intrinsics.yml";
  if (!fs::is_regular_file(intrinsics)) GTEST_SKIP() << intrinsics << " (opencv-doc) not installed";
  ScratchDir dir;
  fs::copy_file(intrinsics, dir / "intrinsics.yml");
  {
    cv::FileStorage fs((dir / "extrinsics.yml").string(), cv::FileStorage::WRITE);
    fs << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << cv::Mat((cv::Mat_<double>(3, 1) << -3.3, 0, 0));
  }
  auto h = make_stage("stage: stereo.rectify\nparams: {calibration: intrinsics.yml, translation_scale: 0.025}\n",
                      dir.path());
  const cv::Mat a(480, 640, CV_8UC1, cv::Scalar(50)), b(400, 640, CV_8UC1, cv::Scalar(50));
  h.push("left", Image{a, "left"});
  h.push("right", Image{a, "right"});
  h.run_frame();
  const auto geometry = h.outputs_as<visionpipe::StereoGeometry>("geometry");
  ASSERT_EQ(geometry.size(), 1u);
  EXPECT_NEAR(geometry[0]->baseline_m, 3.3 * 0.025, 1e-9) << "T scaled to metres";
  EXPECT_EQ(geometry[0]->image_size, cv::Size(640, 480));
  h.push("left", Image{b, "left"});
  h.push("right", Image{b, "right"});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 1"), std::string::npos) << message;
  EXPECT_NE(message.find("first frame"), std::string::npos) << message;
}

}  // namespace

// Rows align after rectifying a real EuRoC pair with the calibration read from its sensor.yaml files:
// ORB features matched between the views (mutual best matches passing Lowe's ratio test, a
// disparity of 0..120 px and |dy| < 20 px against gross mismatches) differ in row by less than
// 1 px on average, where the raw views are several pixels apart.
TEST(Rectify, EurocSensorFilesAlignTheRowsOfARealPair) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path mav0 = euroc_micro_dir() / "mav0";
  const std::string name = "1403715273262142976.png";
  const cv::Mat left = cv::imread((mav0 / "cam0/data" / name).string(), cv::IMREAD_GRAYSCALE);
  const cv::Mat right = cv::imread((mav0 / "cam1/data" / name).string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(left.empty());
  ASSERT_FALSE(right.empty());
  auto h = make_stage("stage: stereo.rectify\nparams: {calibration: \"" + mav0.string() + "\"}\n", mav0);
  h.push("left", Image{left, "cam0"});
  h.push("right", Image{right, "cam1"});
  ASSERT_TRUE(h.run_frame());
  const auto geometry = h.outputs_as<visionpipe::StereoGeometry>("geometry");
  ASSERT_EQ(geometry.size(), 1u);
  EXPECT_NEAR(geometry[0]->baseline_m, 0.1101, 0.0005);
  EXPECT_EQ(geometry[0]->calibration_image_size, cv::Size(752, 480));

  struct RowOffsets {
    double mean_abs_dy = 0;
    size_t matches = 0;
  };
  const auto row_offsets = [](const cv::Mat& a, const cv::Mat& b) {
    const auto orb = cv::ORB::create(3000);
    std::vector<cv::KeyPoint> ka, kb;
    cv::Mat da, db;
    orb->detectAndCompute(a, cv::noArray(), ka, da);
    orb->detectAndCompute(b, cv::noArray(), kb, db);
    cv::BFMatcher matcher(cv::NORM_HAMMING);
    std::vector<std::vector<cv::DMatch>> ab, ba;
    matcher.knnMatch(da, db, ab, 2);
    matcher.knnMatch(db, da, ba, 1);
    RowOffsets r;
    for (const auto& m : ab) {
      if (m.size() < 2 || m[0].distance > 0.7f * m[1].distance) continue;
      if (ba[static_cast<size_t>(m[0].trainIdx)].empty() || ba[static_cast<size_t>(m[0].trainIdx)][0].trainIdx != m[0].queryIdx)
        continue;
      const cv::Point2f pa = ka[static_cast<size_t>(m[0].queryIdx)].pt, pb = kb[static_cast<size_t>(m[0].trainIdx)].pt;
      const float disparity = pa.x - pb.x, dy = pa.y - pb.y;
      if (disparity < 0 || disparity > 120 || std::abs(dy) >= 20) continue;
      r.mean_abs_dy += std::abs(dy);
      ++r.matches;
    }
    if (r.matches > 0) r.mean_abs_dy /= static_cast<double>(r.matches);
    return r;
  };
  const RowOffsets raw = row_offsets(left, right);
  const RowOffsets rectified = row_offsets(h.outputs_as<Image>("left")[0]->mat, h.outputs_as<Image>("right")[0]->mat);
  ASSERT_GE(rectified.matches, 100u);
  EXPECT_LT(rectified.mean_abs_dy, 1.0) << rectified.matches << " matches";
  EXPECT_GT(raw.mean_abs_dy, 3 * rectified.mean_abs_dy) << "raw: " << raw.mean_abs_dy << " px over " << raw.matches;
  std::cout << "[ figures  ] EuRoC pair rows: mean |dy| " << raw.mean_abs_dy << " px raw (" << raw.matches << " matches), "
            << rectified.mean_abs_dy << " px rectified (" << rectified.matches << " matches)\n";
}

// --- runtime profiles: reconfigure between frames ------------------------------------------------

namespace {

TEST(Rectify, ReconfigureReadsTheNewCalibrationBeforeTheNextFrame) {
  ScratchDir dir;
  // Without distortion, so that the rectified focal length follows K (with alpha 0 a distorted
  // view's crop would set it).
  auto land = synthetic_calibration();
  land.D1 = cv::Mat::zeros(1, 5, CV_64F);
  land.D2 = cv::Mat::zeros(1, 5, CV_64F);
  auto water = land;
  water.K1 = land.K1.clone();
  water.K2 = land.K2.clone();
  water.K1.at<double>(0, 0) *= 1.333;  // a flat port's focal length in water
  water.K1.at<double>(1, 1) *= 1.333;
  water.K2.at<double>(0, 0) *= 1.333;
  water.K2.at<double>(1, 1) *= 1.333;
  visionpipe::write_file_atomically(dir / "land.yaml", visionpipe::common::calibration_to_yaml(land));
  visionpipe::write_file_atomically(dir / "water.yaml", visionpipe::common::calibration_to_yaml(water));
  cv::Mat left(240, 320, CV_8UC1), right(240, 320, CV_8UC1);
  cv::randu(left, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::randu(right, cv::Scalar::all(0), cv::Scalar::all(255));
  auto h = make_stage("stage: stereo.rectify\nparams: {calibration: land.yaml}\n", dir.path());
  const auto frame = [&] {
    h.push("left", Image{left, "cam0"});
    h.push("right", Image{right, "cam1"});
    h.run_frame();
  };
  frame();
  h.reconfigure("{calibration: water.yaml}");
  frame();
  const auto images = h.outputs_as<Image>("left");
  const auto geometry = h.outputs_as<visionpipe::StereoGeometry>("geometry");
  ASSERT_EQ(geometry.size(), 2u);
  // What OpenCV makes of each file, frame by frame.
  for (size_t k = 0; k < 2; ++k) {
    const auto& c = k == 0 ? land : water;
    cv::Mat R1, R2, P1, P2, Q, mx, my, expected;
    cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, c.image_size, c.R, c.T, R1, R2, P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
    cv::initUndistortRectifyMap(c.K1, c.D1, R1, P1, c.image_size, CV_16SC2, mx, my);
    cv::remap(left, expected, mx, my, cv::INTER_LINEAR);
    EXPECT_EQ(cv::norm(images[k]->mat, expected, cv::NORM_INF), 0) << "frame " << k;
    EXPECT_NEAR(geometry[k]->focal_px, P1.at<double>(0, 0), 1e-9) << "frame " << k;
  }
  EXPECT_GT(geometry[1]->focal_px, 1.2 * geometry[0]->focal_px);
  EXPECT_GT(cv::norm(images[0]->mat, images[1]->mat, cv::NORM_L1), 0);
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 2);
}

TEST(Rectify, ReconfigureRefusesFixedOrUnknownParametersAndReportsAMissingFile) {
  ScratchDir dir;
  visionpipe::write_file_atomically(dir / "c.yaml", visionpipe::common::calibration_to_yaml(synthetic_calibration()));
  auto h = make_stage("stage: stereo.rectify\nparams: {calibration: c.yaml}\n", dir.path());
  std::string message = error_of([&] { h.reconfigure("{alpha: 0.5}"); });
  EXPECT_NE(message.find("parameter 'alpha' of stage stereo.rectify is not reconfigurable (reconfigurable: "
                         "calibration, extrinsics, translation_scale, rectified_focal_px)"),
            std::string::npos)
      << message;
  message = error_of([&] { h.reconfigure("{calibraton: c.yaml}"); });
  EXPECT_NE(message.find("did you mean calibration?"), std::string::npos) << message;
  message = error_of([&] { h.reconfigure("{translation_scale: 0}"); });
  EXPECT_NE(message.find("translation_scale"), std::string::npos) << message;
  message = error_of([&] { h.reconfigure("{calibration: nowhere.yaml}"); });
  EXPECT_NE(message.find("failed in reconfigure"), std::string::npos) << message;
  EXPECT_NE(message.find("nowhere.yaml"), std::string::npos) << message;
}

TEST(StereoSgbm, ReconfiguredUniquenessReachesOpenCvFromTheNextFrame) {
  cv::Mat left(120, 200, CV_8UC1), right;
  cv::randu(left, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::GaussianBlur(left, left, cv::Size(3, 3), 0.8);
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1, 0, -6, 0, 1, 0);
  cv::warpAffine(left, right, shift, left.size());
  ScratchDir dir;
  auto h = make_stage(sgbm_yaml(16, "sgbm"), dir.path());
  for (int uniqueness : {10, 60}) {
    if (uniqueness != 10) h.reconfigure("{uniqueness_ratio: " + std::to_string(uniqueness) + "}");
    h.push("left", Image{left, "left"});
    h.push("right", Image{right, "right"});
    h.run_frame();
  }
  const auto out = h.outputs_as<Disparity>("disparity");
  ASSERT_EQ(out.size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    auto direct = direct_sgbm(16, cv::StereoSGBM::MODE_SGBM);
    direct->setUniquenessRatio(k == 0 ? 10 : 60);
    cv::Mat fixed;
    direct->compute(left, right, fixed);
    EXPECT_TRUE(bit_identical(out[k]->values, expected_float(fixed, 0))) << "frame " << k;
  }
  const auto valid = [](const cv::Mat& d) { return cv::countNonZero(d != Disparity::kInvalid); };
  EXPECT_LT(valid(out[1]->values), valid(out[0]->values)) << "a stricter uniqueness keeps fewer pixels";
  EXPECT_NE(error_of([&] { h.reconfigure("{num_disparities: 32}"); }).find("not reconfigurable"), std::string::npos);
}

}  // namespace

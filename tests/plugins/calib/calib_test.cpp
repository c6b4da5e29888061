// calib.stereo_calibrate on OpenCV's sample chessboards, the calibration file reader on our and
// OpenCV's layouts, and stereo.rectify with the result (rows of the two views must line up).
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/io.hpp>

#include "../parallel_pair_calibration.hpp"
#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"

namespace {

using namespace vp_test;
using namespace vp_stereo_test;
using visionpipe::Image;

std::string calibrate_yaml(const std::string& params) {
  return "stage: calib.stereo_calibrate\nparams: " + params + "\n";
}

cv::Mat gray(const fs::path& file) {
  cv::Mat m = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
  EXPECT_FALSE(m.empty()) << file;
  return m;
}

// Runs the calibration stage over the opencv-doc pairs plus one blank pair (no board: skipped).
visionpipe::Metrics calibrate_samples(const ScratchDir& dir, const std::string& output, const std::string& more = "") {
  auto h = make_stage(
      calibrate_yaml("{board_columns: 9, board_rows: 6, square_size_m: 0.025, calibration: " + output + more + "}"),
      dir.path());
  const auto pairs = opencv_chessboard_pairs();
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (i == 3) {  // a view without a board, in the middle of the sequence
      const cv::Mat blank(480, 640, CV_8UC1, cv::Scalar(128));
      h.push("left", Image{blank, "left"});
      h.push("right", Image{blank, "right"});
      h.run_frame();
    }
    // Named as io.image_sequence and io.image_pairs name them: the file, without its folder.
    h.push("left", Image{gray(pairs[i].first), "left", pairs[i].first.filename().string()});
    h.push("right", Image{gray(pairs[i].second), "right", pairs[i].second.filename().string()});
    h.run_frame();
  }
  h.close();
  return h.metrics();
}

// The calibration file names each used view by its two files (the sources say them), so a bad
// view can be found; the blank view had no source and is skipped anyway.
TEST(StereoCalibrate, ViewsAreNamedByTheirFiles) {
  VP_REQUIRE_OPENCV_SAMPLES();
  ScratchDir dir;
  calibrate_samples(dir, "stereo.yaml");
  const auto c = visionpipe::common::load_stereo_calibration(dir / "stereo.yaml");
  const auto pairs = opencv_chessboard_pairs();
  ASSERT_EQ(c.views.size(), pairs.size());
  for (size_t i = 0; i < pairs.size(); ++i)
    EXPECT_EQ(c.views[i], pairs[i].first.filename().string() + " | " + pairs[i].second.filename().string());
}

TEST(StereoCalibrate, OpenCvSampleBoardsGivePlausibleRmsAndBaseline) {
  VP_REQUIRE_OPENCV_SAMPLES();
  ScratchDir dir;
  const auto m = calibrate_samples(dir, "stereo.yaml").values;
  const double views = static_cast<double>(opencv_chessboard_pairs().size());
  EXPECT_EQ(m.at("views_seen_count"), views + 1);
  EXPECT_EQ(m.at("views_skipped_count"), 1) << "the blank view is reported and skipped";
  EXPECT_EQ(m.at("views_used_count"), views);
  // Bounds: corner detection with cornerSubPix on these 640x480 images is good to a few tenths of
  // a pixel, so a correct calibration has an RMS reprojection error well below 1 px (OpenCV's
  // stereo_calib sample reports about 0.5 px on them with its own flags); a wrong board size or a
  // left/right mix-up gives several px.
  EXPECT_GT(m.at("rms_px"), 0.05);
  EXPECT_LT(m.at("rms_px"), 1.0);
  // The sample's cameras are about 3.3 squares apart (OpenCV's stereo_calib prints T of about
  // (-3.3, 0.04, -0.01) squares); with 25 mm squares that is 8.3 cm. 7-10 cm rejects a wrong
  // square size or units (mm vs m) while allowing for calibration noise.
  EXPECT_GT(m.at("baseline_m"), 0.07);
  EXPECT_LT(m.at("baseline_m"), 0.10);
  std::cout << "[ figures  ] rms_px " << m.at("rms_px") << ", left_rms_px " << m.at("left_rms_px")
            << ", right_rms_px " << m.at("right_rms_px") << ", baseline_m " << m.at("baseline_m") << "\n";

  // The file holds everything the issue lists, readable by plain cv::FileStorage.
  cv::FileStorage fs((dir / "stereo.yaml").string(), cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened());
  for (const char* key : {"K1", "D1", "K2", "D2", "R", "T", "E", "F", "R1", "R2", "P1", "P2", "Q", "per_view_rms_px"})
    EXPECT_FALSE(fs[key].empty()) << key;
  EXPECT_EQ(static_cast<int>(fs["image_width"]), 640);
  EXPECT_EQ(static_cast<int>(fs["image_height"]), 480);
  cv::Mat D1, per_view;
  fs["D1"] >> D1;
  fs["per_view_rms_px"] >> per_view;
  EXPECT_EQ(D1.total(), 5u) << "k1 k2 p1 p2 k3";
  EXPECT_EQ(per_view.rows, static_cast<int>(views));
  EXPECT_EQ(per_view.cols, 2) << "left and right per view";
  EXPECT_NEAR(static_cast<double>(fs["rms_px"]), m.at("rms_px"), 1e-12);
  EXPECT_EQ(entries(dir.path()), std::vector<std::string>{"stereo.yaml"}) << "no temporary file left";
}

// The ROS camera_info files of the two cameras read back as the same pair as our file: R = R2^T R1
// and T = R2^T t from the rectification (exact up to rounding: stereoRectify aligns the baseline
// with x, so P2 holds all of it).
TEST(StereoCalibrate, RosCameraInfoFilesReadBackAsTheSamePair) {
  VP_REQUIRE_OPENCV_SAMPLES();
  ScratchDir dir;
  calibrate_samples(dir, "stereo.yaml", ", camera_info_left: ros/left.yaml, camera_info_right: ros/right.yaml");
  const auto ours = visionpipe::common::load_stereo_calibration(dir / "stereo.yaml");
  const auto ros = visionpipe::common::load_stereo_calibration(dir / "ros/left.yaml");  // right.yaml beside it
  EXPECT_EQ(ros.image_size, cv::Size(640, 480));
  EXPECT_LT(cv::norm(ros.K1, ours.K1, cv::NORM_INF), 1e-9);
  EXPECT_LT(cv::norm(ros.D2, ours.D2, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(ros.R, ours.R, cv::NORM_INF), 1e-9);
  EXPECT_LT(cv::norm(ros.T, ours.T, cv::NORM_INF), 1e-9) << ros.T << " vs " << ours.T;
  EXPECT_LT(cv::norm(ros.P2, ours.P2, cv::NORM_INF), 1e-9);
  const std::string left = read_text(dir / "ros/left.yaml");
  for (const char* key : {"image_width: 640", "camera_name: left", "camera_matrix:", "distortion_model: plumb_bob",
                          "distortion_coefficients:", "rectification_matrix:", "projection_matrix:"})
    EXPECT_NE(left.find(key), std::string::npos) << key << " in\n" << left;

  // Only one of the two is refused before anything runs.
  const std::string message =
      error_of([&] { make_stage(calibrate_yaml("{camera_info_left: l.yaml}"), dir.path()); });
  EXPECT_NE(message.find("camera_info_right"), std::string::npos) << message;
}

TEST(StereoCalibrate, RectifiedSampleViewsHaveAlignedRows) {
  VP_REQUIRE_OPENCV_SAMPLES();
  ScratchDir dir;
  calibrate_samples(dir, "stereo.yaml");
  auto rectify = make_stage("stage: stereo.rectify\nparams: {calibration: stereo.yaml, alpha: 0}\n", dir.path());
  const auto pairs = opencv_chessboard_pairs();
  double worst_mean_dy = 0, best_raw_mean_dy = 1e9;
  auto mean_row_difference = [](const cv::Mat& left, const cv::Mat& right) {
    std::vector<cv::Point2f> cl, cr;
    EXPECT_TRUE(cv::findChessboardCorners(left, {9, 6}, cl));
    EXPECT_TRUE(cv::findChessboardCorners(right, {9, 6}, cr));
    if (cl.size() != cr.size() || cl.empty()) return 1e9;
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 30, 0.01);
    cv::cornerSubPix(left, cl, {11, 11}, {-1, -1}, criteria);
    cv::cornerSubPix(right, cr, {11, 11}, {-1, -1}, criteria);
    double dy = 0;
    for (size_t k = 0; k < cl.size(); ++k) dy += std::abs(cl[k].y - cr[k].y);
    // Corners must have positive disparity (the right camera is to the right).
    EXPECT_GT(cl[0].x - cr[0].x, 0);
    return dy / static_cast<double>(cl.size());
  };
  for (size_t i = 0; i < 3; ++i) {
    rectify.push("left", Image{gray(pairs[i].first), "left"});
    rectify.push("right", Image{gray(pairs[i].second), "right"});
    rectify.run_frame();
  }
  const auto lefts = rectify.outputs_as<Image>("left");
  const auto rights = rectify.outputs_as<Image>("right");
  ASSERT_EQ(lefts.size(), 3u);
  for (size_t i = 0; i < lefts.size(); ++i) {
    worst_mean_dy = std::max(worst_mean_dy, mean_row_difference(lefts[i]->mat, rights[i]->mat));
    best_raw_mean_dy = std::min(best_raw_mean_dy, mean_row_difference(gray(pairs[i].first), gray(pairs[i].second)));
  }
  // Rectification makes epipolar lines rows: the same corner sits on the same row in both views,
  // to within corner-detection noise, and clearly closer than in the raw views.
  std::cout << "[ figures  ] mean |y_left - y_right| of corners: raw >= " << best_raw_mean_dy
            << " px, rectified <= " << worst_mean_dy << " px\n";
  EXPECT_LT(worst_mean_dy, 0.5);
  EXPECT_LT(worst_mean_dy * 2, best_raw_mean_dy);
  const auto geometry = rectify.outputs_as<visionpipe::StereoGeometry>("geometry");
  ASSERT_EQ(geometry.size(), 3u);
  EXPECT_EQ(geometry[0].get(), geometry[2].get()) << "one shared geometry value for every frame";
  EXPECT_NEAR(geometry[0]->baseline_m, cv::norm(geometry[0]->T), 1e-9);
  EXPECT_EQ(geometry[0]->image_size, cv::Size(640, 480));
}

TEST(StereoCalibrate, TooFewViewsIsAClearErrorAndWritesNothing) {
  VP_REQUIRE_OPENCV_SAMPLES();
  ScratchDir dir;
  auto h = make_stage(calibrate_yaml("{min_views: 5, calibration: stereo.yaml}"), dir.path());
  const auto pairs = opencv_chessboard_pairs();
  for (size_t i = 0; i < 2; ++i) {
    h.push("left", Image{gray(pairs[i].first), "left"});
    h.push("right", Image{gray(pairs[i].second), "right"});
    h.run_frame();
  }
  const std::string message = error_of([&] { h.close(); });
  EXPECT_NE(message.find("only 2 of 2 view(s)"), std::string::npos) << message;
  EXPECT_NE(message.find("min_views = 5"), std::string::npos) << message;
  EXPECT_TRUE(entries(dir.path()).empty());
}

TEST(StereoCalibrate, ViewsOfDifferentSizesNameTheFrame) {
  ScratchDir dir;
  auto h = make_stage(calibrate_yaml("{}"), dir.path());
  h.push("left", Image{cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)), "left"});
  h.push("right", Image{cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)), "right"});
  h.run_frame();
  h.push("left", Image{cv::Mat(40, 64, CV_8UC1, cv::Scalar(0)), "left"});
  h.push("right", Image{cv::Mat(48, 64, CV_8UC1, cv::Scalar(0)), "right"});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 1"), std::string::npos) << message;
  EXPECT_NE(message.find("64x40"), std::string::npos) << message;
}

TEST(StereoCalibrate, BadParametersAreRefusedAtValidation) {
  ScratchDir dir;
  struct Case {
    std::string params, key;
  } cases[] = {
      {"{square_size_m: 0}", "square_size_m"},
      {"{square_size_m: 24.23}", "square_size_m"},  // millimetres given as metres
      {"{square_size: 24.23}", "square_size"},
      {"{square_size: 0.03, square_size_m: 0.03}", "square_size"},
      {"{intrinsics: file}", "intrinsics_file"},
      {"{intrinsics_file: cams.yaml}", "intrinsics_file"},
      {"{outlier_factor: -1}", "outlier_factor"},
      {"{board_columns: 1}", "board_columns"},
      {"{board_columns: 7, board_rows: 7}", "board_rows"},
      {"{intrinsics: guess}", "intrinsics"},
      {"{alpha: 2}", "alpha"},
      {"{min_views: 0}", "min_views"},
  };
  for (const auto& c : cases) {
    const std::string message = error_of([&] { make_stage(calibrate_yaml(c.params), dir.path()); });
    EXPECT_NE(message.find(c.key), std::string::npos) << c.params << ": " << message;
  }
}

// Plausible but suspicious sizes validate with a warning naming the key; the old name still works.
TEST(StereoCalibrate, SquareSizeInMillimetresOrTheOldNameWarns) {
  ScratchDir dir;
  auto h = make_stage(calibrate_yaml("{square_size_m: 5}"), dir.path());
  ASSERT_EQ(h.parameter_warnings().size(), 1u);
  EXPECT_NE(h.parameter_warnings()[0].find("square_size_m"), std::string::npos) << h.parameter_warnings()[0];
  EXPECT_NE(h.parameter_warnings()[0].find("did you give millimetres?"), std::string::npos)
      << h.parameter_warnings()[0];
  auto old_name = make_stage(calibrate_yaml("{square_size: 0.025}"), dir.path());
  ASSERT_EQ(old_name.parameter_warnings().size(), 1u);
  EXPECT_NE(old_name.parameter_warnings()[0].find("deprecated: use 'square_size_m'"), std::string::npos)
      << old_name.parameter_warnings()[0];
  EXPECT_TRUE(make_stage(calibrate_yaml("{square_size_m: 0.025}"), dir.path()).parameter_warnings().empty());
}

// A right list one image shorter must not pair the rest wrongly: the view without a partner is
// refused, naming the frame, and nothing is written.
TEST(StereoCalibrate, ViewWithoutItsPartnerIsRefused) {
  ScratchDir dir;
  auto h = make_stage(calibrate_yaml("{calibration: stereo.yaml}"), dir.path());
  const cv::Mat blank(48, 64, CV_8UC1, cv::Scalar(128));
  h.push("left", Image{blank, "left"});
  h.push("right", Image{blank, "right"});
  h.run_frame();
  h.push("left", Image{blank, "left"});
  const std::string message = error_of([&] { h.run_frame(); });
  EXPECT_NE(message.find("frame 1: a left view without a right one"), std::string::npos) << message;
  EXPECT_NE(message.find("different numbers of views"), std::string::npos) << message;
  EXPECT_TRUE(entries(dir.path()).empty());
}

// Each used view's RMS is reported by its frame in the metrics; a mismatched pair (the right image
// of another board pose) stands out as an outlier, in the file and the metrics.
TEST(StereoCalibrate, PerViewRmsAndAMismatchedPairAsOutlier) {
  VP_REQUIRE_OPENCV_SAMPLES();
  ScratchDir dir;
  auto h = make_stage(calibrate_yaml("{board_columns: 9, board_rows: 6, square_size_m: 0.025, calibration: stereo.yaml}"),
                      dir.path());
  const auto pairs = opencv_chessboard_pairs();
  constexpr size_t kMismatched = 4;
  for (size_t i = 0; i < pairs.size(); ++i) {
    h.push("left", Image{gray(pairs[i].first), "left"});
    h.push("right", Image{gray(pairs[i == kMismatched ? i + 1 : i].second), "right"});
    h.run_frame();
  }
  h.close();
  const auto m = h.metrics().values;
  ASSERT_EQ(m.at("views_used_count"), static_cast<double>(pairs.size()));
  for (size_t i = 0; i < pairs.size(); ++i) EXPECT_EQ(m.count("frame" + std::to_string(i) + "_rms_px"), 1u) << i;
  const double mismatched = m.at("frame" + std::to_string(kMismatched) + "_rms_px");
  EXPECT_GT(mismatched, 3 * m.at("frame0_rms_px")) << "the mismatched pair reprojects badly";
  EXPECT_GE(m.at("outlier_views_count"), 1);
  const auto c = visionpipe::common::load_stereo_calibration(dir / "stereo.yaml");
  EXPECT_NE(std::find(c.outlier_views.begin(), c.outlier_views.end(), "frame " + std::to_string(kMismatched)),
            c.outlier_views.end());
  EXPECT_EQ(c.views.size(), pairs.size());
  std::cout << "[ figures  ] mismatched view " << mismatched << " px, frame 0 " << m.at("frame0_rms_px")
            << " px, rms_px " << m.at("rms_px") << "\n";
}

// The usual workflow: cameras calibrated before, then the pair with their intrinsics fixed.
TEST(StereoCalibrate, FixedIntrinsicsFromAFileAreKept) {
  VP_REQUIRE_OPENCV_SAMPLES();
  ScratchDir dir;
  calibrate_samples(dir, "first.yaml");
  const auto first = visionpipe::common::load_stereo_calibration(dir / "first.yaml");
  auto h = make_stage(calibrate_yaml("{board_columns: 9, board_rows: 6, square_size_m: 0.025, intrinsics: file, "
                                     "intrinsics_file: first.yaml, calibration: pair.yaml}"),
                      dir.path());
  const auto pairs = opencv_chessboard_pairs();
  for (const auto& [left, right] : pairs) {
    h.push("left", Image{gray(left), "left"});
    h.push("right", Image{gray(right), "right"});
    h.run_frame();
  }
  h.close();
  const auto m = h.metrics().values;
  const auto pair = visionpipe::common::load_stereo_calibration(dir / "pair.yaml");
  EXPECT_EQ(cv::norm(pair.K1, first.K1, cv::NORM_INF), 0) << "K1 kept";
  EXPECT_EQ(cv::norm(pair.D2, first.D2, cv::NORM_INF), 0) << "D2 kept";
  EXPECT_LT(m.at("rms_px"), 1.0);
  EXPECT_GT(m.at("baseline_m"), 0.07);
  EXPECT_LT(m.at("baseline_m"), 0.10);
  EXPECT_EQ(m.count("left_rms_px"), 0u) << "no per-camera calibration ran";

  auto c = first;
  c.K1.at<double>(0, 0) = std::numeric_limits<double>::quiet_NaN();
  write_text(dir / "nan.yaml", visionpipe::common::calibration_to_yaml(c));
  const std::string message = error_of([&] {
    auto bad = make_stage(calibrate_yaml("{intrinsics: file, intrinsics_file: nan.yaml}"), dir.path());
    bad.push("left", Image{gray(pairs[0].first), "left"});
    bad.push("right", Image{gray(pairs[0].second), "right"});
    bad.run_frame();
  });
  EXPECT_NE(message.find("nan.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("'K1'"), std::string::npos) << message;
}

// --- the calibration file reader -------------------------------------------------------------

void write_opencv_extrinsics(const fs::path& file) {
  cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
  fs << "R" << cv::Mat::eye(3, 3, CV_64F);
  cv::Mat T = (cv::Mat_<double>(3, 1) << -3.3, 0.0, 0.0);
  fs << "T" << T;
}

TEST(CalibrationFile, ReadsOpenCvsIntrinsicsAndExtrinsicsPair) {
  const fs::path intrinsics = kOpenCvSamples / "intrinsics.yml";
  if (!fs::is_regular_file(intrinsics)) GTEST_SKIP() << intrinsics << " (opencv-doc) not installed";
  ScratchDir dir;
  fs::copy_file(intrinsics, dir / "intrinsics.yml");
  write_opencv_extrinsics(dir / "extrinsics.yml");
  const auto c = visionpipe::common::load_stereo_calibration(dir / "intrinsics.yml");
  EXPECT_NEAR(c.K1.at<double>(0, 0), 534.80326845051309, 1e-9) << "M1 is read as K1";
  EXPECT_NEAR(c.K2.at<double>(0, 2), 334.55744527912015, 1e-9) << "M2 is read as K2";
  EXPECT_EQ(c.D1.cols, 5);
  EXPECT_NEAR(c.T.at<double>(0), -3.3, 1e-12);
  EXPECT_TRUE(c.image_size.empty()) << "OpenCV's files carry no image size";
}

TEST(CalibrationFile, MissingExtrinsicsFileIsNamed) {
  const fs::path intrinsics = kOpenCvSamples / "intrinsics.yml";
  if (!fs::is_regular_file(intrinsics)) GTEST_SKIP() << intrinsics << " (opencv-doc) not installed";
  ScratchDir dir;
  fs::copy_file(intrinsics, dir / "intrinsics.yml");
  const std::string message = error_of([&] { visionpipe::common::load_stereo_calibration(dir / "intrinsics.yml"); });
  EXPECT_NE(message.find("extrinsics.yml"), std::string::npos) << message;
  EXPECT_NE(message.find("'R'"), std::string::npos) << message;
}

TEST(CalibrationFile, MissingOrMisshapenMatrixNamesFileAndKey) {
  ScratchDir dir;
  const fs::path file = dir / "broken.yaml";
  {
    cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
    fs << "K1" << cv::Mat::eye(3, 3, CV_64F) << "D1" << cv::Mat::zeros(1, 5, CV_64F);
    fs << "D2" << cv::Mat::zeros(1, 5, CV_64F) << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << cv::Mat::zeros(3, 1, CV_64F);
  }
  std::string message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("'K2'"), std::string::npos) << message;
  {
    cv::FileStorage fs(file.string(), cv::FileStorage::WRITE);
    fs << "K1" << cv::Mat::eye(3, 3, CV_64F) << "D1" << cv::Mat::zeros(1, 5, CV_64F);
    fs << "K2" << cv::Mat::eye(2, 2, CV_64F) << "D2" << cv::Mat::zeros(1, 5, CV_64F);
    fs << "R" << cv::Mat::eye(3, 3, CV_64F) << "T" << cv::Mat::zeros(3, 1, CV_64F);
  }
  message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
  EXPECT_NE(message.find("'K2'"), std::string::npos) << message;
  EXPECT_NE(message.find("2x2, expected 3x3"), std::string::npos) << message;
  message = error_of([&] { visionpipe::common::load_stereo_calibration(dir / "absent.yaml"); });
  EXPECT_NE(message.find("absent.yaml"), std::string::npos) << message;
  visionpipe::common::StereoCalibration c;
  write_text(file, "this: [is not: a calibration");
  message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
}

visionpipe::common::StereoCalibration plausible_calibration() {
  return parallel_pinhole_pair(500, 501, {320, 240}, 0.12, {640, 480});
}

// Values that would rectify into nothing or triangulate to nowhere are refused with file and key,
// not passed to OpenCV (whose messages are "nt > 0.0" and "buf").
TEST(CalibrationFile, NonFiniteValuesZeroBaselineAndEmptyFileAreNamed) {
  ScratchDir dir;
  const fs::path file = dir / "c.yaml";
  auto c = plausible_calibration();
  c.K2.at<double>(1, 2) = std::numeric_limits<double>::quiet_NaN();
  write_text(file, visionpipe::common::calibration_to_yaml(c));
  std::string message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("'K2'"), std::string::npos) << message;
  EXPECT_NE(message.find("finite"), std::string::npos) << message;

  c = plausible_calibration();
  c.D1.at<double>(0, 1) = std::numeric_limits<double>::infinity();
  write_text(file, visionpipe::common::calibration_to_yaml(c));
  message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
  EXPECT_NE(message.find("'D1'"), std::string::npos) << message;

  c = plausible_calibration();
  c.T = cv::Mat::zeros(3, 1, CV_64F);
  write_text(file, visionpipe::common::calibration_to_yaml(c));
  message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("'T'"), std::string::npos) << message;
  EXPECT_NE(message.find("zero"), std::string::npos) << message;

  write_text(file, "");
  message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
  EXPECT_NE(message.find(file.string()), std::string::npos) << message;
  EXPECT_NE(message.find("is empty"), std::string::npos) << message;

  // OpenCV 4.6's FileStorage never returns from these files (found by fuzzing); yaml-cpp reads them
  // at once, and they are no calibration.
  for (const char* text : {"%YAML:1.0\n---a: 1\n--x-\n", "%YAML:1.0\n---L:1.0\n-D2-\n"}) {
    write_text(file, text);
    message = error_of([&] { visionpipe::common::load_stereo_calibration(file); });
    EXPECT_NE(message.find(file.string()), std::string::npos) << message;
    EXPECT_TRUE(message.find("has no 'K1' or 'M1'") != std::string::npos ||
                message.find("holds no map of keys") != std::string::npos)
        << message;
  }
}

TEST(CalibrationFile, OursRoundTrips) {
  ScratchDir dir;
  visionpipe::common::StereoCalibration c;
  c.K1 = (cv::Mat_<double>(3, 3) << 500, 0, 320, 0, 501, 240, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 502, 0, 321, 0, 503, 241, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << 0.1, -0.2, 0.001, 0.002, 0.03);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.1, 0.2, 0.0, 0.0, 0.0);
  c.R = cv::Mat::eye(3, 3, CV_64F);
  c.T = (cv::Mat_<double>(3, 1) << -0.12, 0.001, 0.002);
  c.image_size = {640, 480};
  c.rms_px = 0.25;
  visionpipe::write_file_atomically(dir / "c.yaml", visionpipe::common::calibration_to_yaml(c));
  const auto back = visionpipe::common::load_stereo_calibration(dir / "c.yaml");
  EXPECT_EQ(cv::norm(back.K1, c.K1, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(back.D1, c.D1, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(back.T, c.T, cv::NORM_INF), 0);
  EXPECT_EQ(back.image_size, c.image_size);
  EXPECT_EQ(back.rms_px, 0.25);
}

}  // namespace

// --- calib.perturb -------------------------------------------------------------------------------

namespace perturb_test {

// A verged 640 x 480 pair with distortion, as a stereo.geometry packet.
std::shared_ptr<const visionpipe::StereoGeometry> truth() {
  auto g = std::make_shared<visionpipe::StereoGeometry>();
  g->K1 = cv::Matx33d(800, 0, 320, 0, 800, 240, 0, 0, 1);
  g->K2 = cv::Matx33d(805, 0, 322, 0, 803, 238, 0, 0, 1);
  g->D1 = {-0.1, 0.05, 0, 0, 0};
  g->D2 = {-0.12, 0.04, 0, 0, 0};
  cv::Mat R;
  cv::Rodrigues(cv::Vec3d(0.01, -0.03, 0.002), R);
  g->R = cv::Matx33d(R);
  g->T = {-0.12, 0.001, 0.002};
  g->calibration_image_size = g->image_size = {640, 480};
  g->left_camera = "cam0";
  g->right_camera = "cam1";
  return g;
}

struct Perturbed {
  std::shared_ptr<const visionpipe::StereoGeometry> geometry;
  visionpipe::Metrics metrics;
};

Perturbed perturb(const std::string& params, int frames = 1) {
  ScratchDir dir;
  auto h = make_stage("stage: calib.perturb\nparams: " + params + "\n", dir.path());
  const auto in = truth();
  for (int k = 0; k < frames; ++k) {
    h.push("geometry", visionpipe::Packet::share(in));
    h.run_frame();
  }
  const auto out = h.outputs_as<visionpipe::StereoGeometry>("geometry");
  EXPECT_EQ(out.size(), static_cast<size_t>(frames));
  if (frames > 1) EXPECT_EQ(out[0].get(), out[1].get()) << "the same input was perturbed twice";
  h.close();
  return {out.empty() ? nullptr : out.front(), h.metrics()};
}

// The rotation between two R's and its axis, measured here, independently of the stage.
cv::Vec3d rotation_between(const cv::Matx33d& from, const cv::Matx33d& to) {
  cv::Vec3d r;
  cv::Rodrigues(cv::Mat(to * from.t()), r);
  return r;
}

}  // namespace perturb_test

TEST(Perturb, NoErrorGivesTheSameCalibrationRectifiedAlike) {
  const auto p = perturb_test::perturb("{}", 2);
  const auto t = perturb_test::truth();
  EXPECT_EQ(cv::norm(cv::Mat(p.geometry->R), cv::Mat(t->R), cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(p.geometry->T - t->T), 0);
  EXPECT_EQ(cv::norm(cv::Mat(p.geometry->K2), cv::Mat(t->K2), cv::NORM_INF), 0);
  EXPECT_EQ(p.geometry->D1, t->D1);
  EXPECT_EQ(p.geometry->left_camera, "cam0");
  cv::Mat R1, R2, P1, P2, Q;
  cv::stereoRectify(cv::Mat(t->K1), t->D1, cv::Mat(t->K2), t->D2, t->image_size, cv::Mat(t->R), cv::Mat(t->T), R1, R2,
                    P1, P2, Q, cv::CALIB_ZERO_DISPARITY, 0);
  EXPECT_LT(cv::norm(cv::Mat(p.geometry->P2), P2, cv::NORM_INF), 1e-9);
  EXPECT_EQ(p.metrics.values.at("rotation_error_deg"), 0);
  EXPECT_EQ(p.metrics.values.at("frames_count"), 2);
}

// The error the stage claims is the error of what it emits, measured on the output against the
// input: the angle and axis of R' Rᵀ, |T' - T|, the focal and principal-point changes.
TEST(Perturb, TheErrorItClaimsIsTheErrorOfItsOutput) {
  const auto t = perturb_test::truth();
  for (const std::string axis : {"x", "y", "z"}) {
    SCOPED_TRACE(axis);
    const auto p = perturb_test::perturb("{rotation_error_deg: 0.05, rotation_axis: " + axis + "}");
    const cv::Vec3d r = perturb_test::rotation_between(t->R, p.geometry->R);
    EXPECT_NEAR(cv::norm(r) * 180 / CV_PI, 0.05, 1e-9);
    const int k = axis == "x" ? 0 : axis == "y" ? 1 : 2;
    EXPECT_NEAR(std::abs(r[k]) / cv::norm(r), 1.0, 1e-9);
    EXPECT_NEAR(p.metrics.values.at("rotation_error_deg"), 0.05, 1e-9);
    EXPECT_EQ(cv::norm(p.geometry->T - t->T), 0);
  }
  // A random axis: a unit vector drawn from the seed, the same again for the same seed.
  const auto a = perturb_test::perturb("{rotation_error_deg: 0.1, seed: 3}");
  const auto b = perturb_test::perturb("{rotation_error_deg: 0.1, seed: 3}");
  const auto other = perturb_test::perturb("{rotation_error_deg: 0.1, seed: 4}");
  const cv::Vec3d ra = perturb_test::rotation_between(t->R, a.geometry->R);
  EXPECT_NEAR(cv::norm(ra) * 180 / CV_PI, 0.1, 1e-9);
  EXPECT_EQ(cv::norm(cv::Mat(a.geometry->R), cv::Mat(b.geometry->R), cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(cv::Mat(a.geometry->R), cv::Mat(other.geometry->R), cv::NORM_INF), 1e-6);

  const auto moved = perturb_test::perturb("{translation_error_mm: 2, translation_axis: z}");
  EXPECT_NEAR(cv::norm(moved.geometry->T - t->T) * 1000, 2.0, 1e-9);
  EXPECT_NEAR(moved.geometry->T[2] - t->T[2], 0.002, 1e-12);
  EXPECT_NEAR(moved.metrics.values.at("translation_error_mm"), 2.0, 1e-9);
  EXPECT_NEAR(moved.metrics.values.at("baseline_error_mm"), (cv::norm(moved.geometry->T) - cv::norm(t->T)) * 1000, 1e-9);
  // The rectification follows the wrong calibration: its baseline is |T'|.
  EXPECT_NEAR(moved.geometry->baseline_m, cv::norm(moved.geometry->T), 1e-12);
  EXPECT_NEAR(-moved.geometry->P2(0, 3) / moved.geometry->P2(0, 0), cv::norm(moved.geometry->T), 1e-9);

  const auto right = perturb_test::perturb(
      "{focal_error_pct: 1, principal_error_px: 3, principal_direction_deg: 90, distortion_k1_error: 0.02, "
      "cameras: right}");
  EXPECT_NEAR(right.geometry->K2(0, 0), 805 * 1.01, 1e-9);
  EXPECT_NEAR(right.geometry->K2(1, 1), 803 * 1.01, 1e-9);
  EXPECT_NEAR(right.geometry->K2(0, 2), 322, 1e-9);
  EXPECT_NEAR(right.geometry->K2(1, 2), 241, 1e-9);
  EXPECT_NEAR(right.geometry->D2[0], -0.10, 1e-12);
  EXPECT_EQ(cv::norm(cv::Mat(right.geometry->K1), cv::Mat(t->K1), cv::NORM_INF), 0);
  EXPECT_EQ(right.geometry->D1, t->D1);
  EXPECT_NEAR(right.metrics.values.at("focal_error_pct_right"), 1.0, 1e-9);
  EXPECT_EQ(right.metrics.values.at("focal_error_pct_left"), 0.0);
  EXPECT_NEAR(right.metrics.values.at("principal_error_px_right"), 3.0, 1e-9);
}

TEST(Perturb, BadParametersAreRefused) {
  const std::pair<const char*, const char*> cases[] = {
      {"{rotation_error_deg: -1}", "rotation_error_deg"}, {"{rotation_error_deg: 50}", "rotation_error_deg"},
      {"{rotation_axis: w}", "x, y, z, random"},          {"{cameras: middle}", "left, right, both"},
      {"{focal_error_pct: 60}", "focal_error_pct"},       {"{translation_error_mm: -2}", "translation_error_mm"},
      {"{seed: -3}", "seed"}};
  ScratchDir dir;
  for (const auto& c : cases) {
    SCOPED_TRACE(c.first);
    // Not a structured binding: clang 14 (the sanitizer build) cannot capture one in the lambda.
    const std::string yaml = std::string("stage: calib.perturb\nparams: ") + c.first + "\n";
    const std::string message = error_of([&] { make_stage(yaml, dir.path()); });
    EXPECT_NE(message.find(c.second), std::string::npos) << message;
  }
}

// The calibration formats the plugins' common library reads besides its own (ROS camera_info,
// Kalibr camchain, a EuRoC sensor.yaml file) and writes (ROS camera_info), and the errors of the
// yaml-cpp reader: file, line and key.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <opencv2/calib3d.hpp>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/common/euroc_calibration.hpp>
#include <visionpipe/error.hpp>

#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"

namespace {

using namespace vp_test;
using visionpipe::common::CameraSide;
using visionpipe::common::load_stereo_calibration;
using visionpipe::common::StereoCalibration;

// A pair with a small relative rotation, rectified by OpenCV: R1, R2, P1, P2 are not trivial.
StereoCalibration rotated_pair() {
  StereoCalibration c;
  c.K1 = (cv::Mat_<double>(3, 3) << 500, 0, 320, 0, 501, 240, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 505, 0, 318, 0, 504, 243, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 5) << -0.21, 0.05, 0.001, -0.0005, 0.0);
  c.D2 = (cv::Mat_<double>(1, 5) << -0.19, 0.04, -0.0007, 0.0002, 0.0);
  cv::Rodrigues(cv::Vec3d(0.01, -0.02, 0.005), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -0.12, 0.002, -0.001);
  c.image_size = {640, 480};
  cv::stereoRectify(c.K1, c.D1, c.K2, c.D2, c.image_size, c.R, c.T, c.R1, c.R2, c.P1, c.P2, c.Q,
                    cv::CALIB_ZERO_DISPARITY, 0);
  c.source = "test";
  return c;
}

TEST(CalibrationFormats, RosCameraInfoPairRoundTrips) {
  ScratchDir dir;
  const StereoCalibration c = rotated_pair();
  write_text(dir / "left.yaml", camera_info_to_yaml(c, CameraSide::kLeft, "narrow_stereo/left"));
  write_text(dir / "right.yaml", camera_info_to_yaml(c, CameraSide::kRight, "narrow_stereo/right"));
  const StereoCalibration back = load_stereo_calibration(dir / "left.yaml");  // right.yaml found beside it
  // R = R2^T R1 and T = R2^T t recover the pair up to rounding (17 digits are written).
  EXPECT_LT(cv::norm(back.R, c.R, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(back.T, c.T, cv::NORM_INF), 1e-12) << back.T;
  EXPECT_LT(cv::norm(back.K2, c.K2, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(back.D1, c.D1, cv::NORM_INF), 1e-15);
  EXPECT_EQ(back.image_size, c.image_size);
  EXPECT_EQ(back.source, (dir / "left.yaml").string() + " + " + (dir / "right.yaml").string());
  // The right file can be named instead.
  fs::rename(dir / "right.yaml", dir / "other.yaml");
  const StereoCalibration named = load_stereo_calibration(dir / "left.yaml", dir / "other.yaml");
  EXPECT_LT(cv::norm(named.T, c.T, cv::NORM_INF), 1e-12);
}

// camera_info as ROS's camera_calibration writes it (its layout and key order; a horizontal pair
// 0.12 m apart, already parallel: identity rectification, P2[0][3] = -fx' * 0.12).
TEST(CalibrationFormats, RosCameraInfoAsRosWritesIt) {
  ScratchDir dir;
  auto info = [](const char* name, double tx) {
    std::ostringstream os;
    os << "image_width: 752\nimage_height: 480\ncamera_name: " << name << "\n"
       << "camera_matrix:\n  rows: 3\n  cols: 3\n  data: [458.654, 0, 367.215, 0, 457.296, 248.375, 0, 0, 1]\n"
       << "distortion_model: plumb_bob\n"
       << "distortion_coefficients:\n  rows: 1\n  cols: 5\n  data: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0]\n"
       << "rectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
       << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [435.2, 0, 367.4, " << tx
       << ", 0, 435.2, 252.2, 0, 0, 0, 1, 0]\n";
    return os.str();
  };
  write_text(dir / "cam_left.yaml", info("left", 0.0));
  write_text(dir / "cam_right.yaml", info("right", -435.2 * 0.12));
  const StereoCalibration c = load_stereo_calibration(dir / "cam_left.yaml");
  EXPECT_NEAR(c.T.at<double>(0), -0.12, 1e-12);
  EXPECT_NEAR(c.T.at<double>(1), 0.0, 1e-15);
  EXPECT_LT(cv::norm(c.R, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF), 1e-15);
  EXPECT_EQ(c.D1.cols, 5);
  EXPECT_EQ(c.image_size, cv::Size(752, 480));
}

// Kalibr's camchain.yaml of the EuRoC rig (T_cn_cnm1 from the recording's sensor files, in the
// layout Kalibr writes, with the keys it adds): the same pair as the EuRoC reader's, baseline 0.1101 m.
TEST(CalibrationFormats, KalibrCamchainOfTheEurocRig) {
  VP_REQUIRE_EUROC_MICRO();
  const StereoCalibration euroc = load_stereo_calibration(vp_stereo_test::euroc_micro_dir());
  std::ostringstream os;
  os.precision(17);
  auto camera = [&](const char* name, const cv::Mat& K, const cv::Mat& D) {
    os << name << ":\n  cam_overlaps: [" << (name[3] == '0' ? 1 : 0) << "]\n  camera_model: pinhole\n"
       << "  distortion_coeffs: [" << D.at<double>(0) << ", " << D.at<double>(1) << ", " << D.at<double>(2) << ", "
       << D.at<double>(3) << "]\n  distortion_model: radtan\n  intrinsics: [" << K.at<double>(0, 0) << ", "
       << K.at<double>(1, 1) << ", " << K.at<double>(0, 2) << ", " << K.at<double>(1, 2) << "]\n"
       << "  resolution: [752, 480]\n  rostopic: /" << name << "/image_raw\n";
  };
  camera("cam0", euroc.K1, euroc.D1);
  camera("cam1", euroc.K2, euroc.D2);
  os << "  T_cn_cnm1:\n";
  for (int r = 0; r < 4; ++r) {
    os << "  - [";
    for (int col = 0; col < 4; ++col) {
      const double v = r == 3 ? (col == 3 ? 1.0 : 0.0) : col < 3 ? euroc.R.at<double>(r, col) : euroc.T.at<double>(r);
      os << (col ? ", " : "") << v;
    }
    os << "]\n";
  }
  ScratchDir dir;
  write_text(dir / "camchain.yaml", os.str());
  const StereoCalibration kalibr = load_stereo_calibration(dir / "camchain.yaml");
  EXPECT_LT(cv::norm(kalibr.R, euroc.R, cv::NORM_INF), 1e-15);
  EXPECT_LT(cv::norm(kalibr.T, euroc.T, cv::NORM_INF), 1e-15);
  EXPECT_LT(cv::norm(kalibr.K1, euroc.K1, cv::NORM_INF), 1e-12);
  EXPECT_EQ(kalibr.image_size, cv::Size(752, 480));
  EXPECT_NEAR(cv::norm(kalibr.T), 0.1101, 0.00005);
  // A EuRoC camera's own sensor.yaml stands for its recording.
  const StereoCalibration by_file =
      load_stereo_calibration(vp_stereo_test::euroc_micro_dir() / "mav0" / "cam0" / "sensor.yaml");
  EXPECT_EQ(cv::norm(by_file.T, euroc.T, cv::NORM_INF), 0);
}

// What goes wrong in a file is said with the file, the line and the key.
// Fisheye (equidistant) pairs: ours with camera_model: fisheye round-trips; ROS camera_info
// writes and reads `equidistant`; Kalibr's camchain with distortion_model: equidistant (TUM VI's
// lens and intrinsics, as its camchain gives them) reads as a fisheye with k1..k4.
TEST(CalibrationFormats, FisheyePairsInOursRosAndKalibr) {
  ScratchDir dir;
  StereoCalibration c = rotated_pair();
  c.lens = visionpipe::LensModel::kFisheye;
  c.D1 = (cv::Mat_<double>(1, 4) << 0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367);
  c.D2 = (cv::Mat_<double>(1, 4) << 0.0034003171, 0.0017662782, -0.0026631257, 0.0003299517);
  write_text(dir / "ours.yaml", visionpipe::common::calibration_to_yaml(c));
  const StereoCalibration ours = load_stereo_calibration(dir / "ours.yaml");
  EXPECT_EQ(ours.lens, visionpipe::LensModel::kFisheye);
  EXPECT_LT(cv::norm(ours.D2, c.D2, cv::NORM_INF), 1e-15);
  // The pinhole's file says so too (and reads back as a pinhole).
  write_text(dir / "pinhole.yaml", visionpipe::common::calibration_to_yaml(rotated_pair()));
  EXPECT_NE(read_text(dir / "pinhole.yaml").find("camera_model: pinhole"), std::string::npos);
  EXPECT_EQ(load_stereo_calibration(dir / "pinhole.yaml").lens, visionpipe::LensModel::kPinhole);

  write_text(dir / "left.yaml", camera_info_to_yaml(c, CameraSide::kLeft, "fisheye/left"));
  write_text(dir / "right.yaml", camera_info_to_yaml(c, CameraSide::kRight, "fisheye/right"));
  EXPECT_NE(read_text(dir / "left.yaml").find("distortion_model: equidistant"), std::string::npos);
  const StereoCalibration ros = load_stereo_calibration(dir / "left.yaml");
  EXPECT_EQ(ros.lens, visionpipe::LensModel::kFisheye);
  EXPECT_LT(cv::norm(ros.D1, c.D1, cv::NORM_INF), 1e-15);
  EXPECT_LT(cv::norm(ros.T, c.T, cv::NORM_INF), 1e-12);

  const std::string camera =
      "  camera_model: pinhole\n  distortion_coeffs: [0.0034823894022493434, 0.0007150348452162257, "
      "-0.0020532361418706202, 0.00020293673591811182]\n  distortion_model: equidistant\n"
      "  intrinsics: [190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504]\n"
      "  resolution: [512, 512]\n";
  write_text(dir / "camchain.yaml", "cam0:\n" + camera + "cam1:\n" + camera +
                                        "  T_cn_cnm1:\n  - [1, 0, 0, -0.101]\n  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n"
                                        "  - [0, 0, 0, 1]\n");
  const StereoCalibration kalibr = load_stereo_calibration(dir / "camchain.yaml");
  EXPECT_EQ(kalibr.lens, visionpipe::LensModel::kFisheye);
  ASSERT_EQ(kalibr.D1.total(), 4u);
  EXPECT_EQ(kalibr.D1.at<double>(2), -0.0020532361418706202);

  // A fisheye in ROS has four coefficients: the writer refuses five.
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  EXPECT_NE(error_of([&] { camera_info_to_yaml(c, CameraSide::kLeft, "x"); }).find("equidistant (a fisheye's 4)"),
            std::string::npos);
}

TEST(CalibrationFormats, ErrorsNameFileLineAndKey) {
  const std::string ours_head =
      "%YAML:1.0\n---\nK1: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n   data: [ 500., 0., 320., 0., 500., 240., 0., 0., 1. ]\n";
  const std::string kalibr =
      "cam0:\n  camera_model: pinhole\n  distortion_coeffs: [0, 0, 0, 0]\n  distortion_model: radtan\n"
      "  intrinsics: [400, 400, 320, 240]\n  resolution: [640, 480]\n"
      "cam1:\n  camera_model: pinhole\n  distortion_coeffs: [0, 0, 0, 0]\n  distortion_model: radtan\n"
      "  intrinsics: [400, 400, 320, 240]\n  resolution: [640, 480]\n";
  std::string deep = "K1: ";
  for (int i = 0; i < 40; ++i) deep += "[";
  for (int i = 0; i < 40; ++i) deep += "]";
  struct Case {
    std::string text;
    std::string expected;
  };
  const Case cases[] = {
      {ours_head + "---\nK2: 1\n", "holds a second YAML document"},
      {deep + "\n", "line 1: nesting deeper than 32 levels"},
      {"K1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  data: [1, 2, 3, 4, 5, 6, 7, 8]\n",
       "line 4: key 'K1' (left camera matrix) has 8 values in 'data', but rows x cols is 3x3"},
      {"K1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  dt: 3d\n  data: [1, 2, 3, 4, 5, 6, 7, 8, 9]\n",
       "line 4: key 'K1' (left camera matrix) has element type '3d'"},
      {"K1: !!opencv-matrix\n  rows: 3\n  cols: 3\n  data: [1, 2, x, 4, 5, 6, 7, 8, 9]\n",
       "line 4: key 'K1' (left camera matrix) holds something that is not a number at row 0, column 2"},
      {"K1: !!opencv-matrix\n  rows: 300000\n  cols: 3\n  data: []\n", "line 2: key 'K1.rows' must be a whole number"},
      {ours_head + "D1: [0, 0, 0, 0, 0]\nK2: [[1, 0, 0], [0, 1, 0]]\n",
       "line 9: key 'K2' (right camera matrix) is 2x3, expected 3x3"},
      {kalibr, "line 8: 'cam1' has no 'T_cn_cnm1'"},
      {kalibr + "  T_cn_cnm1:\n  - [2, 0, 0, -0.1]\n  - [0, 1, 0, 0]\n  - [0, 0, 1, 0]\n  - [0, 0, 0, 1]\n",
       "line 14: 'cam1.T_cn_cnm1' is not a rigid transform"},
      {"cam0: {camera_model: omni}\ncam1: {camera_model: pinhole}\n", "line 1: 'cam0.camera_model' is 'omni'; only pinhole"},
      {ours_head + "camera_model: kannala\n", "line 8: key 'camera_model' is 'kannala'; expected pinhole"},
      {"camera_model: fisheye\n" + ours_head.substr(14) + "D1: [0.01, 0, 0, 0, 0]\n",
       "key 'D1' (left fisheye distortion k1 k2 k3 k4) is 1x5, expected 1x4"},
      {"image_width: 640\nimage_height: 480\ncamera_matrix: {rows: 3, cols: 3, data: [1, 0, 0, 0, 1, 0, 0, 0, 1]}\n",
       "is a ROS camera_info file of one camera; name the right camera's file"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.text);
    ScratchDir dir;
    const fs::path file = dir / "calibration.yaml";
    write_text(file, c.text);
    const std::string message = error_of([&] { load_stereo_calibration(file); });
    EXPECT_NE(message.find("calibration file '" + file.string() + "'"), std::string::npos) << message;
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(CalibrationFormats, RosPairWithoutItsRightFileOrOfTwoSizesIsRefused) {
  ScratchDir dir;
  const StereoCalibration c = rotated_pair();
  write_text(dir / "left.yaml", camera_info_to_yaml(c, CameraSide::kLeft, "left"));
  std::string message = error_of([&] { load_stereo_calibration(dir / "left.yaml"); });
  EXPECT_NE(message.find((dir / "right.yaml").string() + "' does not exist"), std::string::npos) << message;
  StereoCalibration smaller = c;
  smaller.image_size = {320, 240};
  write_text(dir / "right.yaml", camera_info_to_yaml(smaller, CameraSide::kRight, "right"));
  message = error_of([&] { load_stereo_calibration(dir / "left.yaml"); });
  EXPECT_NE(message.find("different image sizes: 640x480 and 320x240"), std::string::npos) << message;
  // A calibration without rectification cannot be written as camera_info.
  StereoCalibration bare = c;
  bare.R1 = cv::Mat();
  message = error_of([&] { camera_info_to_yaml(bare, CameraSide::kLeft, "left"); });
  EXPECT_NE(message.find("needs the image size, the camera matrix, the distortion and the rectification"),
            std::string::npos)
      << message;
}

}  // namespace

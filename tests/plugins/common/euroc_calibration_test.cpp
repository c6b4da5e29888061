// The EuRoC sensor.yaml reader of the plugins' common library: the real micro recording's stereo
// extrinsics (T_c1_c0 = inv(T_B_c1) T_B_c0) and intrinsics, its use through
// load_stereo_calibration, and the errors of malformed sensor files.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/common/euroc_calibration.hpp>
#include <visionpipe/error.hpp>

#include "../stage_test_support.hpp"
#include "../stereo/stereo_test_data.hpp"

namespace {

using namespace vp_test;
using visionpipe::common::load_euroc_stereo_calibration;
using visionpipe::common::load_stereo_calibration;

TEST(EurocCalibration, MicroRecordingGivesItsBaselineAndIntrinsics) {
  VP_REQUIRE_EUROC_MICRO();
  const fs::path folder = vp_stereo_test::euroc_micro_dir();
  const auto c = load_euroc_stereo_calibration(folder);
  // The data's README: T = [-0.110074, 0.000399, -0.000854] m, a baseline of 0.1101 m.
  EXPECT_NEAR(c.T.at<double>(0), -0.110074, 1e-6);
  EXPECT_NEAR(c.T.at<double>(1), 0.000399, 1e-6);
  EXPECT_NEAR(c.T.at<double>(2), -0.000854, 1e-6);
  EXPECT_NEAR(cv::norm(c.T), 0.1101, 0.0005);
  const cv::Mat should_be_identity = c.R.t() * c.R;
  EXPECT_LT(cv::norm(should_be_identity, cv::Mat::eye(3, 3, CV_64F), cv::NORM_INF), 1e-9);
  // Nearly parallel cameras: the relative rotation is under a degree.
  const double angle_deg = std::acos((cv::trace(c.R)[0] - 1) / 2) * 180 / M_PI;
  EXPECT_LT(angle_deg, 1.0);
  EXPECT_GT(angle_deg, 0.1);
  EXPECT_EQ(c.image_size, cv::Size(752, 480));
  EXPECT_DOUBLE_EQ(c.K1.at<double>(0, 0), 458.654);
  EXPECT_DOUBLE_EQ(c.K1.at<double>(1, 1), 457.296);
  EXPECT_DOUBLE_EQ(c.K1.at<double>(0, 2), 367.215);
  EXPECT_DOUBLE_EQ(c.K1.at<double>(1, 2), 248.375);
  EXPECT_DOUBLE_EQ(c.K2.at<double>(0, 2), 379.999);
  EXPECT_DOUBLE_EQ(c.D1.at<double>(0), -0.28340811);
  EXPECT_DOUBLE_EQ(c.D2.at<double>(3), -3.55590700e-05);
  // Through the general reader, by the recording's folder or its mav0, the same.
  for (const fs::path& named : {folder, folder / "mav0"}) {
    const auto general = load_stereo_calibration(named);
    EXPECT_EQ(cv::norm(general.T, c.T, cv::NORM_INF), 0);
    EXPECT_EQ(cv::norm(general.K2, c.K2, cv::NORM_INF), 0);
  }
}

// A camera sensor.yaml with EuRoC's keys, `replace` substituted for the line starting with its key.
std::string sensor_yaml(double tx, const std::string& key = "", const std::string& line = "") {
  std::vector<std::pair<std::string, std::string>> lines = {
      {"%YAML", "%YAML:1.0"},
      {"sensor_type", "sensor_type: camera"},
      {"T_BS", "T_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, " + std::to_string(tx) +
                   ",\n         0.0, 1.0, 0.0, 0.0,\n         0.0, 0.0, 1.0, 0.0,\n         0.0, 0.0, 0.0, 1.0]"},
      {"resolution", "resolution: [640, 480]"},
      {"camera_model", "camera_model: pinhole"},
      {"intrinsics", "intrinsics: [400.0, 401.0, 320.0, 240.0] #fu, fv, cu, cv"},
      {"distortion_model", "distortion_model: radial-tangential"},
      {"distortion_coefficients", "distortion_coefficients: [-0.2, 0.05, 0.001, 0.0005]"},
  };
  std::string text;
  for (const auto& [k, l] : lines) text += (k == key ? line : l) + "\n";
  return text;
}

void write_rig(const ScratchDir& dir, const std::string& cam1_yaml) {
  fs::create_directories(dir / "mav0/cam0");
  fs::create_directories(dir / "mav0/cam1");
  write_text(dir / "mav0/cam0/sensor.yaml", sensor_yaml(0.0));
  write_text(dir / "mav0/cam1/sensor.yaml", cam1_yaml);
}

TEST(EurocCalibration, ExtrinsicsAreTheRightCameraSeenFromTheLeft) {
  ScratchDir dir;
  // cam1 0.12 m along the body's x axis from cam0, both with identity rotation: p_c1 = p_c0 - 0.12 x.
  write_rig(dir, sensor_yaml(0.12));
  const auto c = load_euroc_stereo_calibration(dir.path());
  EXPECT_NEAR(c.T.at<double>(0), -0.12, 1e-12);
  EXPECT_EQ(c.image_size, cv::Size(640, 480));
  EXPECT_EQ(c.source, (dir / "mav0/cam0/sensor.yaml").string() + " + " + (dir / "mav0/cam1/sensor.yaml").string());
}

TEST(EurocCalibration, MalformedSensorFilesNameFileAndKey) {
  struct Case {
    const char* key;
    const char* line;
    const char* expected;
  };
  const Case cases[] = {
      {"intrinsics", "intrinsics: [400.0, 401.0, 320.0]", "'intrinsics' must be a list of 4 numbers"},
      {"intrinsics", "", "has no 'intrinsics'"},
      {"camera_model", "camera_model: omni", "'camera_model' is 'omni'; only pinhole"},
      {"distortion_model", "distortion_model: equidistant", "only radial-tangential"},
      {"resolution", "resolution: [320, 240]", "give different resolutions: 640x480 and 320x240"},
      {"T_BS", "T_BS:\n  cols: 4\n  rows: 4\n  data: [2.0, 0.0, 0.0, 0.1, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]",
       "'T_BS' is not a rigid transform"},
      {"T_BS", "T_BS:\n  cols: 4\n  rows: 3\n  data: [1.0]", "'T_BS' must have rows: 4 and cols: 4"},
      {"T_BS", "T_BS:\n  cols: 4\n  rows: 4\n  data: [1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0]",
       "put both cameras at one place"},
      {"distortion_coefficients", "distortion_coefficients: [-0.2, 0.05, 0.001, zero]", "is not a number"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    ScratchDir dir;
    write_rig(dir, sensor_yaml(0.1, c.key, c.line));
    const std::string message = error_of([&] { load_stereo_calibration(dir.path()); });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
    EXPECT_NE(message.find((dir / "mav0/cam1/sensor.yaml").string()), std::string::npos) << message;
  }
  ScratchDir not_euroc;
  const std::string message = error_of([&] { load_stereo_calibration(not_euroc.path()); });
  EXPECT_NE(message.find("is a folder, not a calibration file"), std::string::npos) << message;
}

}  // namespace

// geometry.stereo_calibration through the one-stage harness: the file's calibration as the
// geometry packet, and a runtime profile's new file (reconfigure) in the packet from the next frame.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/io.hpp>

#include "../parallel_pair_calibration.hpp"
#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;
using visionpipe::StereoGeometry;

visionpipe::common::StereoCalibration calibration(double focal_px) {
  return parallel_pinhole_pair(focal_px, focal_px, {160, 120}, 0.1, {320, 240});
}

class StereoCalibrationStage : public ::testing::Test {
 protected:
  void SetUp() override {
    visionpipe::write_file_atomically(dir_ / "land.yaml", visionpipe::common::calibration_to_yaml(calibration(200)));
    visionpipe::write_file_atomically(dir_ / "water.yaml", visionpipe::common::calibration_to_yaml(calibration(266.6)));
  }
  void frame(visionpipe::testing::StageHarness& h) {
    const cv::Mat image(240, 320, CV_8UC1, cv::Scalar(0));
    h.push("left", Image{image, "cam0"});
    h.push("right", Image{image, "cam1"});
    h.run_frame();
  }
  ScratchDir dir_;
};

TEST_F(StereoCalibrationStage, ReconfigureGivesTheNewFilesGeometryFromTheNextFrame) {
  auto h = make_stage("stage: geometry.stereo_calibration\nparams: {calibration: land.yaml}\n", dir_.path());
  frame(h);
  frame(h);
  h.reconfigure("{calibration: water.yaml}");
  frame(h);
  const auto g = h.outputs_as<StereoGeometry>("geometry");
  ASSERT_EQ(g.size(), 3u);
  EXPECT_DOUBLE_EQ(g[0]->K1(0, 0), 200);
  EXPECT_EQ(g[0], g[1]) << "one shared value while the calibration stays";
  EXPECT_DOUBLE_EQ(g[2]->K1(0, 0), 266.6);
  EXPECT_DOUBLE_EQ(g[2]->K2(1, 1), 266.6);
  EXPECT_NEAR(g[2]->baseline_m, 0.1, 1e-12);
  EXPECT_EQ(g[2]->left_camera, "cam0") << "the camera names are the images' again";
  h.close();
  EXPECT_EQ(h.metrics().values.at("frames_count"), 3);
}

TEST_F(StereoCalibrationStage, ReconfigureRefusesAFixedParameterAndNamesAMissingFile) {
  auto h = make_stage("stage: geometry.stereo_calibration\nparams: {calibration: land.yaml}\n", dir_.path());
  std::string message = error_of([&] { h.reconfigure("{zero_disparity: false}"); });
  EXPECT_NE(message.find("parameter 'zero_disparity' of stage geometry.stereo_calibration is not reconfigurable"),
            std::string::npos)
      << message;
  message = error_of([&] { h.reconfigure("{calibration: gone.yaml}"); });
  EXPECT_NE(message.find("failed in reconfigure"), std::string::npos) << message;
  EXPECT_NE(message.find("gone.yaml"), std::string::npos) << message;
}

}  // namespace

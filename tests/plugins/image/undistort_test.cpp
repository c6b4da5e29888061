// image.undistort through the one-stage harness: an image distorted with a known radial-tangential
// lens comes back to the pinhole image; the maps equal OpenCV's; the camera is found in rig,
// scene and stereo calibration files; bad parameters, files and frames are refused by name.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/io.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;

const cv::Matx33d kK(400, 0, 319.5, 0, 410, 239.5, 0, 0, 1);
const cv::Vec<double, 5> kD(-0.28, 0.09, 0.001, -0.0015, -0.01);  // k1 k2 p1 p2 k3: strong barrel

std::string rig_yaml() {
  return "name: test-rig\nrig:\n  cameras:\n"
         "    - name: front\n      intrinsics: {fx: 400, fy: 410, cx: 319.5, cy: 239.5, width: 640, height: 480}\n"
         "      distortion: {k1: -0.28, k2: 0.09, p1: 0.001, p2: -0.0015, k3: -0.01}\n"
         "      pose: {position: [0, 0, 1]}\n"
         "    - name: back\n      intrinsics: {fx: 300, fy: 300, cx: 159.5, cy: 119.5, width: 320, height: 240}\n";
}

// A smooth pattern of the pinhole image (so that bilinear resampling errors stay small).
double pattern(double u, double v) { return 127.5 + 100.0 * std::sin(u / 9.0) * std::cos(v / 11.0); }

// The image the distorted lens takes: pixel (u, v) of it shows the pinhole pixel that
// cv::undistortPoints maps it to.
cv::Mat distorted_image() {
  std::vector<cv::Point2f> pixels;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) pixels.emplace_back(static_cast<float>(u), static_cast<float>(v));
  std::vector<cv::Point2f> ideal;
  cv::undistortPoints(pixels, ideal, cv::Mat(kK), cv::Mat(kD), cv::noArray(), cv::Mat(kK));
  cv::Mat out(480, 640, CV_8UC1);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const cv::Point2f p = ideal[static_cast<size_t>(v) * 640 + u];
      out.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(pattern(p.x, p.y));
    }
  return out;
}

cv::Mat pinhole_image() {
  cv::Mat out(480, 640, CV_8UC1);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) out.at<std::uint8_t>(v, u) = cv::saturate_cast<std::uint8_t>(pattern(u, v));
  return out;
}

double mean_abs_difference(const cv::Mat& a, const cv::Mat& b, const cv::Rect& inside) {
  cv::Mat diff;
  cv::absdiff(a(inside), b(inside), diff);
  return cv::mean(diff)[0];
}

struct Undistorted {
  cv::Mat image;
  visionpipe::Metrics metrics;
};

Undistorted undistort(const ScratchDir& dir, const std::string& params, const Image& in) {
  auto h = make_stage("stage: image.undistort\nparams: " + params + "\n", dir.path());
  h.push("image", in);
  h.run_frame();
  const auto out = h.outputs_as<Image>("image");
  EXPECT_EQ(out.size(), 1u);
  Undistorted u{out.empty() ? cv::Mat() : out[0]->mat.clone(), {}};
  if (!out.empty()) {
    EXPECT_EQ(out[0]->camera, in.camera);
  }
  h.close();
  u.metrics = h.metrics();
  return u;
}

}  // namespace

TEST(Undistort, ADistortedImageComesBackToThePinholeImage) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig_yaml());
  const cv::Mat distorted = distorted_image(), pinhole = pinhole_image();
  const auto out = undistort(dir, "{calibration: rig.yaml, camera: front}", Image{distorted, "front"});
  // The central part, which the distorted view covers (barrel: the corners fall outside it).
  const cv::Rect inside(120, 90, 400, 300);
  const double before = mean_abs_difference(distorted, pinhole, inside);
  const double after = mean_abs_difference(out.image, pinhole, inside);
  std::cout << "[ figures  ] mean |image - pinhole| over the centre: distorted " << before << ", undistorted "
            << after << " grey levels\n";
  EXPECT_GT(before, 20.0);
  EXPECT_LT(after, 1.5);
  EXPECT_EQ(out.metrics.values.at("fx_px"), 400.0);
  EXPECT_EQ(out.metrics.values.at("cy_px"), 239.5);
}

TEST(Undistort, EqualsOpenCvsMapsAndRemap) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig_yaml());
  cv::Mat color(480, 640, CV_8UC3);
  cv::randu(color, cv::Scalar::all(0), cv::Scalar::all(255));
  for (const double alpha : {-1.0, 0.0, 1.0}) {
    SCOPED_TRACE(alpha);
    const auto out = undistort(dir, "{calibration: rig.yaml, camera: front, alpha: " + std::to_string(alpha) + "}",
                               Image{color, "front"});
    const cv::Mat new_K = alpha < 0 ? cv::Mat(kK) : cv::getOptimalNewCameraMatrix(kK, kD, {640, 480}, alpha);
    cv::Mat mx, my, expected;
    cv::initUndistortRectifyMap(kK, kD, cv::Mat(), new_K, {640, 480}, CV_16SC2, mx, my);
    cv::remap(color, expected, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    ASSERT_EQ(out.image.size(), expected.size());
    EXPECT_EQ(cv::norm(out.image, expected, cv::NORM_INF), 0.0);
    EXPECT_DOUBLE_EQ(out.metrics.values.at("fx_px"), new_K.at<double>(0, 0));
  }
}

// A fisheye camera of a rig file (share/rigs/panoramic_fisheye.yaml: model: fisheye, k1..k4) is
// undistorted with cv::fisheye's maps: equal to them for alpha -1 (K kept) and for alpha as
// cv::fisheye's balance; and not what the pinhole model would give.
TEST(Undistort, AFisheyeCameraGoesThroughCvFisheye) {
  ScratchDir dir;
  const fs::path rig = fs::path(VISIONPIPE_SOURCE_DIR) / "share" / "rigs" / "panoramic_fisheye.yaml";
  const cv::Matx33d K(377.46, 0, 428.5, 0, 377.46, 199.5, 0, 0, 1);
  const cv::Vec4d D(0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182);
  cv::Mat color(400, 858, CV_8UC3);
  cv::randu(color, cv::Scalar::all(0), cv::Scalar::all(255));
  for (const double alpha : {-1.0, 0.5}) {
    SCOPED_TRACE(alpha);
    const auto out = undistort(dir, "{calibration: " + rig.string() + ", camera: pair1_left, alpha: " +
                                        std::to_string(alpha) + "}", Image{color, "pair1_left"});
    cv::Mat new_K = cv::Mat(K);
    if (alpha >= 0)
      cv::fisheye::estimateNewCameraMatrixForUndistortRectify(K, D, {858, 400}, cv::Matx33d::eye(), new_K, alpha);
    cv::Mat mx, my, expected, pinhole_x, pinhole_y, pinhole;
    cv::fisheye::initUndistortRectifyMap(K, D, cv::Matx33d::eye(), new_K, {858, 400}, CV_16SC2, mx, my);
    cv::remap(color, expected, mx, my, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    EXPECT_EQ(cv::norm(out.image, expected, cv::NORM_INF), 0.0);
    EXPECT_DOUBLE_EQ(out.metrics.values.at("fx_px"), new_K.at<double>(0, 0));
    cv::initUndistortRectifyMap(K, cv::Vec4d(D), cv::Mat(), new_K, {858, 400}, CV_16SC2, pinhole_x, pinhole_y);
    cv::remap(color, pinhole, pinhole_x, pinhole_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    EXPECT_GT(cv::norm(out.image, pinhole, cv::NORM_L1), 0.0) << "the fisheye was undistorted as a pinhole";
  }
}

TEST(Undistort, EveryKindOfFileNamesItsCameras) {
  ScratchDir dir;
  // A stereo calibration: camera right is K2, D2.
  visionpipe::common::StereoCalibration c;
  c.K1 = (cv::Mat_<double>(3, 3) << 300, 0, 160, 0, 300, 120, 0, 0, 1);
  c.K2 = cv::Mat(kK).clone();
  c.D1 = cv::Mat::zeros(1, 5, CV_64F);
  c.D2 = cv::Mat(kD).reshape(1, 1).clone();
  c.R = cv::Mat::eye(3, 3, CV_64F);
  c.T = (cv::Mat_<double>(3, 1) << -0.1, 0, 0);
  c.image_size = {640, 480};
  visionpipe::write_file_atomically(dir / "pair.yaml", visionpipe::common::calibration_to_yaml(c));
  const cv::Mat distorted = distorted_image();
  const auto right = undistort(dir, "{calibration: pair.yaml, camera: right}", Image{distorted, "cam1"});
  EXPECT_LT(mean_abs_difference(right.image, pinhole_image(), cv::Rect(120, 90, 400, 300)), 1.5);
  // The service-robot scene's ceiling camera has no distortion: the image passes unchanged.
  const fs::path scene = fs::path(VISIONPIPE_SOURCE_DIR) / "share/scenes/service_robot.yaml";
  const auto ceiling = undistort(dir, "{calibration: \"" + scene.string() + "\", camera: ceiling}", Image{distorted, "ceiling"});
  EXPECT_EQ(cv::norm(ceiling.image, distorted, cv::NORM_INF), 0.0);
  EXPECT_EQ(ceiling.metrics.values.at("fx_px"), 320.0);
  // A rig camera that is not there: the message lists the rig's cameras.
  write_text(dir / "rig.yaml", rig_yaml());
  std::string message = error_of([&] { undistort(dir, "{calibration: rig.yaml, camera: side}", Image{distorted, "side"}); });
  EXPECT_NE(message.find("rig.yaml"), std::string::npos) << message;
  EXPECT_NE(message.find("front, back"), std::string::npos) << message;
  message = error_of([&] { undistort(dir, "{calibration: pair.yaml, camera: cam0}", Image{distorted, "cam0"}); });
  EXPECT_NE(message.find("'left' and 'right'"), std::string::npos) << message;
  write_text(dir / "bad.yaml", "rig:\n  cameras:\n    - name: front\n      intrinsics: {fx: 400, fy: 400, cx: 1, cy: 1, "
                               "width: 640, height: 480}\n      distortion: {k4: 0.1}\n");
  message = error_of([&] { undistort(dir, "{calibration: bad.yaml, camera: front}", Image{distorted, "front"}); });
  EXPECT_NE(message.find("line 5"), std::string::npos) << message;
  EXPECT_NE(message.find("k4"), std::string::npos) << message;
}

TEST(Undistort, FramesOfAnotherSizeOrCameraNameTheFrame) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig_yaml());
  const cv::Mat small(240, 320, CV_8UC1, cv::Scalar(9));
  std::string message = error_of([&] { undistort(dir, "{calibration: rig.yaml, camera: front}", Image{small, "front"}); });
  EXPECT_NE(message.find("frame 0"), std::string::npos) << message;
  EXPECT_NE(message.find("320x240"), std::string::npos) << message;
  EXPECT_NE(message.find("640x480"), std::string::npos) << message;
  message = error_of([&] { undistort(dir, "{calibration: rig.yaml, camera: back}", Image{small, "front"}); });
  EXPECT_NE(message.find("camera 'front'"), std::string::npos) << message;
}

TEST(Undistort, BadParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  write_text(dir / "rig.yaml", rig_yaml());
  struct Case {
    std::string params, expected;
  } cases[] = {
      {"{camera: front}", "calibration"},
      {"{calibration: rig.yaml}", "camera"},
      {"{calibration: rig.yaml, camera: \"\"}", "camera"},
      {"{calibration: rig.yaml, camera: front, alpha: 1.5}", "alpha"},
      {"{calibration: rig.yaml, camera: front, alpha: -0.5}", "alpha"},
      {"{calibration: rig.yaml, camera: front, interpolation: area}", "interpolation"},
      {"{calibration: nowhere.yaml, camera: front}", "nowhere.yaml"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.params);
    const std::string message = error_of([&] {
      auto h = make_stage("stage: image.undistort\nparams: " + c.params + "\n", dir.path());
      h.push("image", Image{cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), "front"});
      h.run_frame();
    });
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

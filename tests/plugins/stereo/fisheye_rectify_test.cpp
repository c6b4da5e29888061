// stereo.rectify and stereo.rectify_detections on a fisheye (equidistant) pair, through the one-stage
// harness: the stage equals cv::fisheye::stereoRectify + initUndistortRectifyMap + remap; points
// seen by both cameras land on the same rectified row; a box moves to where its point is drawn;
// calibration files with a bad lens model or coefficient count, and bad parameters, are refused.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/common/calibration_file.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/io.hpp>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::StereoGeometry;
using visionpipe::common::StereoCalibration;

constexpr int kWidth = 640, kHeight = 480;

// A wide-angle fisheye pair that is not parallel: the right camera 0.1 m over, turned 2 deg in yaw
// and 1 deg in roll, slightly different intrinsics; both lenses the TUM VI cam0 lens's k1..k4
// (share/rigs/panoramic_fisheye.yaml), f = 250 px: 640 px hold 2 x 73 deg.
StereoCalibration fisheye_pair() {
  StereoCalibration c;
  c.lens = visionpipe::LensModel::kFisheye;
  c.K1 = (cv::Mat_<double>(3, 3) << 250, 0, 319.5, 0, 250.4, 239.5, 0, 0, 1);
  c.K2 = (cv::Mat_<double>(3, 3) << 251.2, 0, 321.0, 0, 251.5, 238.2, 0, 0, 1);
  c.D1 = (cv::Mat_<double>(1, 4) << 0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367);
  c.D2 = (cv::Mat_<double>(1, 4) << 0.0034003171, 0.0017662782, -0.0026631257, 0.0003299517);
  cv::Rodrigues(cv::Vec3d(0, 2 * CV_PI / 180, 1 * CV_PI / 180), c.R);
  c.T = (cv::Mat_<double>(3, 1) << -0.1, 0.002, 0.001);
  c.image_size = {kWidth, kHeight};
  return c;
}

// Points in front of the left camera, up to about 50 deg off its axis, 1-4 m away, at least
// 40 px apart in the left image.
std::vector<cv::Point3d> scene_points() {
  std::vector<cv::Point3d> points;
  for (int i = -3; i <= 3; ++i)
    for (int j = -2; j <= 2; ++j) {
      const double yaw = i * 15 * CV_PI / 180, pitch = j * 14 * CV_PI / 180;
      const double range = 1.0 + 0.4 * ((i + 3 + 2 * (j + 2)) % 8);
      points.emplace_back(range * std::sin(yaw) * std::cos(pitch), range * std::sin(pitch),
                          range * std::cos(yaw) * std::cos(pitch));
    }
  return points;
}

// One Gaussian dot (sigma 1.5 px) per pixel position, float image (no 8-bit rounding).
cv::Mat dots(const std::vector<cv::Point2d>& at) {
  cv::Mat image(kHeight, kWidth, CV_32FC1, cv::Scalar(0));
  for (const cv::Point2d& p : at)
    for (int v = static_cast<int>(p.y) - 7; v <= static_cast<int>(p.y) + 7; ++v)
      for (int u = static_cast<int>(p.x) - 7; u <= static_cast<int>(p.x) + 7; ++u) {
        if (u < 0 || v < 0 || u >= kWidth || v >= kHeight) continue;
        const double d2 = (u - p.x) * (u - p.x) + (v - p.y) * (v - p.y);
        image.at<float>(v, u) += static_cast<float>(std::exp(-d2 / (2 * 1.5 * 1.5)));
      }
  return image;
}

// Intensity centroid of the window of radius 6 px around `near` (the dots are >= 15 px apart).
cv::Point2d centroid_near(const cv::Mat& image, cv::Point2d near) {
  double sum = 0, su = 0, sv = 0;
  for (int v = static_cast<int>(std::lround(near.y)) - 6; v <= static_cast<int>(std::lround(near.y)) + 6; ++v)
    for (int u = static_cast<int>(std::lround(near.x)) - 6; u <= static_cast<int>(std::lround(near.x)) + 6; ++u) {
      if (u < 0 || v < 0 || u >= image.cols || v >= image.rows) continue;
      const double w = image.at<float>(v, u);
      sum += w;
      su += w * u;
      sv += w * v;
    }
  return {su / sum, sv / sum};
}

struct Views {
  std::vector<cv::Point2d> left, right;  // original (fisheye) pixels of scene_points()
};

Views project(const StereoCalibration& c) {
  Views v;
  cv::Vec3d rvec;
  cv::Rodrigues(c.R, rvec);
  const cv::Vec3d t(c.T.at<double>(0), c.T.at<double>(1), c.T.at<double>(2));
  cv::fisheye::projectPoints(scene_points(), v.left, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), c.K1, c.D1);
  cv::fisheye::projectPoints(scene_points(), v.right, rvec, t, c.K2, c.D2);
  return v;
}

struct Rectified {
  cv::Mat left, right;
  StereoGeometry geometry;
};

Rectified rectify(const std::string& params, const fs::path& dir, const cv::Mat& left, const cv::Mat& right) {
  auto h = make_stage("stage: stereo.rectify\nparams: {calibration: fisheye.yaml, " + params + "}\n", dir);
  h.push("left", Image{left, "l"});
  h.push("right", Image{right, "r"});
  h.run_frame();
  Rectified out;
  out.left = h.outputs_as<Image>("left").at(0)->mat;
  out.right = h.outputs_as<Image>("right").at(0)->mat;
  out.geometry = *h.outputs_as<StereoGeometry>("geometry").at(0);
  return out;
}

// Where cv::fisheye puts an original pixel in the rectified view (R, P) of the geometry.
cv::Point2d moved(const cv::Point2d& p, const cv::Matx33d& K, const std::vector<double>& D, const cv::Matx33d& R,
                  const cv::Matx34d& P) {
  std::vector<cv::Point2d> in{p}, out;
  cv::fisheye::undistortPoints(in, out, cv::Mat(K), cv::Mat(D), cv::Mat(R), cv::Mat(P.get_minor<3, 3>(0, 0)));
  return out[0];
}

}  // namespace

// The stage is cv::fisheye's rectification: geometry and images bit-identical to calling it
// directly, for cv::fisheye's balance (alpha) and fov_scale.
TEST(FisheyeRectify, EqualsOpenCvsFisheyeStereoRectifyAndRemap) {
  ScratchDir dir;
  const StereoCalibration c = fisheye_pair();
  visionpipe::write_file_atomically(dir / "fisheye.yaml", visionpipe::common::calibration_to_yaml(c));
  cv::Mat left(kHeight, kWidth, CV_8UC1), right(kHeight, kWidth, CV_8UC1);
  cv::randu(left, cv::Scalar::all(0), cv::Scalar::all(255));
  cv::randu(right, cv::Scalar::all(0), cv::Scalar::all(255));
  const Rectified r = rectify("alpha: 0.5, fov_scale: 1.2", dir.path(), left, right);
  EXPECT_EQ(r.geometry.lens, visionpipe::LensModel::kFisheye);

  cv::Mat R1, R2, P1, P2, Q, m1x, m1y, m2x, m2y, expect_left, expect_right;
  cv::fisheye::stereoRectify(c.K1, c.D1, c.K2, c.D2, c.image_size, c.R, c.T, R1, R2, P1, P2, Q,
                             cv::CALIB_ZERO_DISPARITY, c.image_size, 0.5, 1.2);
  cv::fisheye::initUndistortRectifyMap(c.K1, c.D1, R1, P1, c.image_size, CV_16SC2, m1x, m1y);
  cv::fisheye::initUndistortRectifyMap(c.K2, c.D2, R2, P2, c.image_size, CV_16SC2, m2x, m2y);
  cv::remap(left, expect_left, m1x, m1y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(right, expect_right, m2x, m2y, cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  EXPECT_EQ(cv::norm(r.left, expect_left, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(r.right, expect_right, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(cv::Mat(r.geometry.P1), P1, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(cv::Mat(r.geometry.P2), P2, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(cv::Mat(r.geometry.Q), Q, cv::NORM_INF), 0);
  EXPECT_NEAR(r.geometry.baseline_m, cv::norm(c.T), 1e-9);
  // fov_scale divides the focal length balance chose: 1.2 gives a focal 1.2 times shorter.
  const Rectified plain = rectify("alpha: 0.5", dir.path(), left, right);
  EXPECT_NEAR(plain.geometry.focal_px / r.geometry.focal_px, 1.2, 1e-9);
  // Not what the pinhole model would do with the same K and the first four coefficients.
  auto pinhole = c;
  pinhole.lens = visionpipe::LensModel::kPinhole;
  visionpipe::write_file_atomically(dir / "fisheye.yaml", visionpipe::common::calibration_to_yaml(pinhole));
  const Rectified wrong = rectify("alpha: 0.5", dir.path(), left, right);
  EXPECT_GT(cv::norm(wrong.left, plain.left, cv::NORM_L1), 0);
}

// Rectified rows align: each scene point, drawn as a dot at its fisheye pixel in both views, is
// found (intensity centroid) at the same rectified row in both, for a 200 px rectified focal length
// (2 x 58 deg across 640 px) and for cv::fisheye's own choice (balance 0).
// Bounds: a dot's centroid after remap is not exactly the moved centre: the maps' 1/32 px
// fixed-point steps, bilinear interpolation of a 1.5 px Gaussian, and above all the warp's
// magnification changing across the dot far off axis (the rectified pinhole stretches radially by
// 1 / cos^2 of the angle), which shifts the centroid outwards: measured up to 0.108 px (f 200) and
// 0.092 px (balance 0) against cv::fisheye::undistortPoints, bound 0.2 px. That shift is nearly
// the same in both views (the same point, seen from 0.1 m apart), so it mostly cancels between
// rows: measured 0.039 / 0.034 px, bound 0.1 px. Without rectification (or with a wrong model) the
// rows of this pair differ by pixels (2 deg yaw, 1 deg roll).
TEST(FisheyeRectify, APointsRectifiedRowIsTheSameInBothViews) {
  ScratchDir dir;
  const StereoCalibration c = fisheye_pair();
  visionpipe::write_file_atomically(dir / "fisheye.yaml", visionpipe::common::calibration_to_yaml(c));
  const Views seen = project(c);
  const cv::Mat left = dots(seen.left), right = dots(seen.right);
  double raw_rows = 0;
  for (size_t i = 0; i < seen.left.size(); ++i) raw_rows = std::max(raw_rows, std::abs(seen.left[i].y - seen.right[i].y));
  EXPECT_GT(raw_rows, 2.0) << "the unrectified rows differ by pixels";
  for (const std::string params : {"rectified_focal_px: 200", "alpha: 0"}) {
    SCOPED_TRACE(params);
    const Rectified r = rectify(params, dir.path(), left, right);
    const StereoGeometry& g = r.geometry;
    double worst_row = 0, worst_prediction = 0;
    int scored = 0;
    for (size_t i = 0; i < seen.left.size(); ++i) {
      const cv::Point2d pl = moved(seen.left[i], g.K1, g.D1, g.R1, g.P1);
      const cv::Point2d pr = moved(seen.right[i], g.K2, g.D2, g.R2, g.P2);
      const auto inside = [&](const cv::Point2d& p) { return p.x > 8 && p.y > 8 && p.x < kWidth - 9 && p.y < kHeight - 9; };
      if (!inside(pl) || !inside(pr)) continue;
      const cv::Point2d found_left = centroid_near(r.left, pl), found_right = centroid_near(r.right, pr);
      worst_row = std::max(worst_row, std::abs(found_left.y - found_right.y));
      worst_prediction = std::max({worst_prediction, cv::norm(found_left - pl), cv::norm(found_right - pr)});
      ++scored;
    }
    EXPECT_GE(scored, 20) << "most of the 35 points are in both rectified views";
    EXPECT_LT(worst_row, 0.1) << "rectified rows differ";
    EXPECT_LT(worst_prediction, 0.2) << "the maps and cv::fisheye::undistortPoints disagree";
  }
}

// stereo.rectify_detections on the fisheye geometry: a small box around each dot moves to where
// the dot is drawn in the rectified left view (cv::fisheye::undistortPoints for the outline).
// Bound 0.1 px as above: the moved box's centre is the moved point to second order in the box's
// 2 px size.
TEST(FisheyeRectify, BoxesMoveToWhereTheirPointsAreDrawn) {
  ScratchDir dir;
  const StereoCalibration c = fisheye_pair();
  visionpipe::write_file_atomically(dir / "fisheye.yaml", visionpipe::common::calibration_to_yaml(c));
  const Views seen = project(c);
  const Rectified r = rectify("rectified_focal_px: 200", dir.path(), dots(seen.left), dots(seen.right));
  Detections boxes;
  boxes.camera = "l";
  boxes.image_size = {kWidth, kHeight};
  for (const cv::Point2d& p : seen.left) boxes.items.push_back({cv::Rect2d(p.x - 1, p.y - 1, 2, 2), 1.0, 0, "dot"});
  auto h = make_stage("stage: stereo.rectify_detections\nparams: {view: left, border_margin_px: 0}\n", dir.path());
  h.push("detections", boxes);
  h.push("geometry", visionpipe::Packet::share(std::make_shared<const StereoGeometry>(r.geometry)));
  h.run_frame();
  const auto out = h.outputs_as<Detections>("detections");
  ASSERT_EQ(out.size(), 1u);
  ASSERT_GE(out[0]->items.size(), 20u);
  double worst = 0;
  for (const Detection& d : out[0]->items) {
    const cv::Point2d centre(d.box.x + d.box.width / 2, d.box.y + d.box.height / 2);
    if (centre.x < 8 || centre.y < 8 || centre.x > kWidth - 9 || centre.y > kHeight - 9) continue;
    worst = std::max(worst, cv::norm(centroid_near(r.left, centre) - centre));
  }
  EXPECT_LT(worst, 0.1);
}

// A calibration file's lens model is checked when the stage opens: an unknown camera_model, a
// fisheye with five coefficients, a pinhole with three; and the parameters are checked at
// validation: fov_scale's range, fov_scale beside a fixed rectified focal length.
TEST(FisheyeRectify, BadLensModelsAndParametersAreRefusedNamingTheKey) {
  ScratchDir dir;
  const std::string text = visionpipe::common::calibration_to_yaml(fisheye_pair());
  ASSERT_NE(text.find("camera_model: fisheye"), std::string::npos) << "the writer records the model";
  const auto with = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const size_t at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return t.replace(at, from.size(), to);
  };
  write_text(dir / "unknown.yaml", with("camera_model: fisheye", "camera_model: omnidir"));
  StereoCalibration c = fisheye_pair();
  c.D1 = (cv::Mat_<double>(1, 5) << 0.01, 0, 0, 0, 0);  // a pinhole's vector under the fisheye model
  write_text(dir / "five.yaml", visionpipe::common::calibration_to_yaml(c));
  c.lens = visionpipe::LensModel::kPinhole;
  c.D1 = (cv::Mat_<double>(1, 3) << 0.01, 0, 0);
  write_text(dir / "three.yaml", visionpipe::common::calibration_to_yaml(c));
  struct Case {
    std::string file, words;
  } cases[] = {
      {"unknown.yaml", "key 'camera_model' is 'omnidir'; expected pinhole"},
      {"five.yaml", "key 'D1' (left fisheye distortion k1 k2 k3 k4) is 1x5, expected 1x4"},
      {"three.yaml", "key 'D1' (left distortion) is 1x3, expected 1x4..14"},
  };
  const cv::Mat blank(kHeight, kWidth, CV_8UC1, cv::Scalar(0));
  for (const Case& bad : cases) {
    const std::string message = error_of([&] {
      auto h = make_stage("stage: stereo.rectify\nparams: {calibration: " + bad.file + "}\n", dir.path());
      h.push("left", Image{blank, "l"});
      h.push("right", Image{blank, "r"});
      h.run_frame();
    });
    EXPECT_NE(message.find(bad.file + "', line "), std::string::npos) << "names the file and line: " << message;
    EXPECT_NE(message.find(bad.words), std::string::npos) << message;
  }
  for (const auto& [yaml, words] : std::vector<std::pair<std::string, std::string>>{
           {"{calibration: c.yaml, fov_scale: 0.05}", "fov_scale"},
           {"{calibration: c.yaml, fov_scale: 20}", "fov_scale"},
           {"{calibration: c.yaml, fov_scale: 1.5, rectified_focal_px: 200}", "fov_scale would be ignored"}}) {
    const std::string stage_yaml = "stage: stereo.rectify\nparams: " + yaml + "\n";  // lambdas may not capture bindings (C++17)
    const std::string message = error_of([&] { make_stage(stage_yaml, dir.path()); });
    EXPECT_NE(message.find(words), std::string::npos) << yaml << "\n" << message;
  }
}

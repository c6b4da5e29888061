// The renderer against independent analytic geometry: projection, depth, disparity, poses,
// anti-aliasing, photometric options, determinism across thread counts.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>

#include "scene.hpp"
#include "sim_test_util.hpp"
#include "simulator.hpp"

namespace {

using namespace visionpipe::sim;
using visionpipe::Disparity;

constexpr double kDeg = M_PI / 180.0;

cv::Vec3d apply(const visionpipe::RigidTransform& t, const cv::Vec3d& p) { return t.rotation * p + t.translation; }

bool same_bytes(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && a.isContinuous() && b.isContinuous() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

std::unique_ptr<Simulator> simulator(const std::string& yaml, RenderSettings settings = {}) {
  return std::make_unique<Simulator>(parse_scene(yaml, "test.yaml"), settings);
}

// Intensity-weighted centroid of a grey image on a black background.
cv::Point2d centroid(const cv::Mat& grey) {
  double sum = 0, su = 0, sv = 0;
  for (int v = 0; v < grey.rows; ++v)
    for (int u = 0; u < grey.cols; ++u) {
      const double w = grey.at<std::uint8_t>(v, u);
      sum += w;
      su += w * u;
      sv += w * v;
    }
  return {su / sum, sv / sum};
}

// Direction (optical frame, z = 1) of the centre of a sphere's projected ellipse: the midpoint of
// the two tangent rays in the plane of the optical axis and the sphere centre.
cv::Point2d ellipse_centre_ray(const cv::Vec3d& c, double radius) {
  const double distance = cv::norm(c);
  const double theta = std::acos(c[2] / distance), alpha = std::asin(radius / distance);
  const double m = 0.5 * (std::tan(theta + alpha) + std::tan(theta - alpha));
  const double r = std::hypot(c[0], c[1]);
  return {m * c[0] / r, m * c[1] / r};
}

std::string disc_scene(const std::string& distortion) {
  return "background: black\n"
         "rig:\n"
         "  cameras:\n"
         "    - name: cam\n"
         "      intrinsics: {fx: 250, fy: 250, cx: 99.3, cy: 80.6, width: 200, height: 160}\n" +
         distortion +
         "      mono: true\n"
         "objects:\n"
         "  - {name: dot, type: sphere, radius: 0.05, pose: {position: [2.0, 0.23, -0.11]},\n"
         "     material: {color: white, lit: false}}\n";
}

TEST(Render, KnownPointLandsOnTheRightPixel) {
  RenderSettings exact;
  exact.antialias = RenderSettings::Antialias::kAll;
  exact.samples = 8;
  for (const std::string& distortion : {std::string(), std::string("      distortion: {k1: -0.2, k2: 0.05, p1: 0.001, p2: -0.002}\n")}) {
    SCOPED_TRACE(distortion.empty() ? "pinhole" : "distorted");
    auto sim = simulator(disc_scene(distortion), exact);
    const SimFrame f = sim->render(0);
    // World (2.0, 0.23, -0.11) with the camera at the origin looking along +x: optical (-0.23, 0.11, 2).
    const cv::Vec3d c(-0.23, 0.11, 2.0);
    const auto& truth = f.truth.objects.at(0);
    EXPECT_NEAR(cv::norm(truth.position_camera[0] - cv::Point3d(c)), 0.0, 1e-12);
    const CameraModel& m = sim->scene().cameras[0].model;
    const cv::Mat k = (cv::Mat_<double>(3, 3) << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
    const cv::Mat d = (cv::Mat_<double>(1, 5) << m.distortion.k1, m.distortion.k2, m.distortion.p1, m.distortion.p2, m.distortion.k3);
    std::vector<cv::Point2d> centre_px, ellipse_px;
    cv::projectPoints(std::vector<cv::Point3d>{cv::Point3d(c)}, cv::Vec3d(), cv::Vec3d(), k, d, centre_px);
    const cv::Point2d ray = ellipse_centre_ray(c, 0.05);
    cv::projectPoints(std::vector<cv::Point3d>{{ray.x, ray.y, 1.0}}, cv::Vec3d(), cv::Vec3d(), k, d, ellipse_px);
    ASSERT_TRUE(truth.center_px[0]);
    EXPECT_NEAR(truth.center_px[0]->x, centre_px[0].x, 1e-9);
    EXPECT_NEAR(truth.center_px[0]->y, centre_px[0].y, 1e-9);
    const cv::Point2d seen = centroid(f.views[0].image);
    EXPECT_NEAR(seen.x, ellipse_px[0].x, 0.02) << "rendered disc centroid vs projection";
    EXPECT_NEAR(seen.y, ellipse_px[0].y, 0.02);
    ASSERT_TRUE(truth.box[0]);
    EXPECT_TRUE(truth.box[0]->contains(seen));
  }
}

TEST(Render, FisheyeDrawsAPointWhereTheModelProjectsIt) {
  // A small white ball 35 deg off a fisheye's axis, 92 px from the centre (a pinhole of the same
  // focal length would put it at 105 px, off the 200 px-wide image): the rendered centroid sits where cv::fisheye::projectPoints puts the
  // ball's centre, the box holds it, and the depth is the ray-sphere distance.
  RenderSettings exact;
  exact.antialias = RenderSettings::Antialias::kAll;
  exact.samples = 8;
  const double off_axis = 35 * CV_PI / 180, distance = 2.0;
  const cv::Vec3d c(distance * std::sin(off_axis), 0.1, distance * std::cos(off_axis));  // optical frame
  auto sim = simulator(
      "background: black\n"
      "rig:\n"
      "  cameras:\n"
      "    - name: cam\n"
      "      intrinsics: {fx: 150, fy: 150, cx: 99.5, cy: 59.5, width: 200, height: 120}\n"
      "      model: fisheye\n"
      "      fisheye: {k1: 0.0034823894, k2: 0.0007150348, k3: -0.0020532361, k4: 0.0002029367}\n"
      "      mono: true\n"
      "objects:\n"
      "  - {name: dot, type: sphere, radius: 0.02, pose: {position: [" + std::to_string(c[2]) + ", " +
          std::to_string(-c[0]) + ", " + std::to_string(-c[1]) + "]},\n"
      "     material: {color: white, lit: false}}\n",
      exact);
  const SimFrame f = sim->render(0);
  const auto& truth = f.truth.objects.at(0);
  const CameraModel& m = sim->scene().cameras[0].model;
  const cv::Mat k = (cv::Mat_<double>(3, 3) << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
  const cv::Mat d = (cv::Mat_<double>(1, 4) << m.fisheye.k1, m.fisheye.k2, m.fisheye.k3, m.fisheye.k4);
  std::vector<cv::Point2d> centre_px;
  cv::fisheye::projectPoints(std::vector<cv::Point3d>{truth.position_camera[0]}, centre_px, cv::Vec3d(), cv::Vec3d(), k, d);
  ASSERT_TRUE(truth.center_px[0]);
  EXPECT_NEAR(truth.center_px[0]->x, centre_px[0].x, 1e-9);
  EXPECT_NEAR(truth.center_px[0]->y, centre_px[0].y, 1e-9);
  EXPECT_GT(centre_px[0].x - m.cx, 90.0) << "the ball is well off axis";
  const cv::Point2d seen = centroid(f.views[0].image);
  // The ball subtends 0.57 deg: its image is symmetric about the centre's projection to first
  // order; the second-order shift (the fisheye's scale changing across the ball) and the 8x8
  // supersampling's quantisation remain: measured 0.022 px radially, 0.0007 px across. 0.05 px
  // leaves room for both and still catches a lens model off by a tenth of a pixel.
  EXPECT_NEAR(seen.x, centre_px[0].x, 0.05) << "rendered ball centroid vs projection";
  EXPECT_NEAR(seen.y, centre_px[0].y, 0.05);
  ASSERT_TRUE(truth.box[0]);
  EXPECT_TRUE(truth.box[0]->contains(seen));
  // Depth at the centre pixel: z of the ray's first hit on the sphere (analytic, float storage).
  const int u = static_cast<int>(std::lround(seen.x)), v = static_cast<int>(std::lround(seen.y));
  double x = 0, y = 0;
  ASSERT_TRUE(m.pixel_to_ray(u, v, x, y));
  const cv::Vec3d dir = cv::normalize(cv::Vec3d(x, y, 1));
  const double b = dir.dot(c), disc = b * b - (c.dot(c) - 0.02 * 0.02);
  ASSERT_GT(disc, 0);
  EXPECT_NEAR(f.views[0].depth.at<float>(v, u), (b - std::sqrt(disc)) * dir[2], 1e-5);
}

TEST(Render, AFisheyePairHasNoDisparityTruth) {
  // A fisheye pair's views are not row-aligned until rectified: f B / Z over the left view would be
  // a disparity no matcher sees, so the simulator gives none (sim.scene sends no packet).
  auto sim = simulator(
      "rig:\n"
      "  cameras:\n"
      "    - {name: l, model: fisheye, intrinsics: {fx: 60, fy: 60, cx: 31.5, cy: 23.5, width: 64, height: 48}}\n"
      "    - {name: r, model: fisheye, intrinsics: {fx: 60, fy: 60, cx: 31.5, cy: 23.5, width: 64, height: 48}, pose: {position: [0, -0.1, 0]}}\n"
      "  stereo_pairs: [{left: l, right: r}]\n"
      "objects:\n"
      "  - {name: ball, type: sphere, radius: 0.3, pose: {position: [2, 0, 0]}}\n");
  const SimFrame f = sim->render(0);
  ASSERT_EQ(f.disparities.size(), 1u);
  EXPECT_TRUE(f.disparities[0].empty());
  EXPECT_GT(cv::countNonZero(f.views[0].depth > 0), 0) << "the views themselves are rendered";
}

TEST(Render, DepthAtObjectPixelsIsTheAnalyticRaySphereDistance) {
  auto sim = simulator(
      "rig:\n"
      "  pose: {position: [0.3, -0.2, 0.1], yaw_deg: 20, pitch_deg: -5}\n"
      "  cameras:\n"
      "    - name: cam\n"
      "      intrinsics: {fx: 180, fy: 175, cx: 80.2, cy: 59.7, width: 160, height: 120}\n"
      "      distortion: {k1: -0.1, k2: 0.01}\n"
      "      pose: {position: [0.05, 0.02, 0.1], yaw_deg: -10, roll_deg: 4}\n"
      "objects:\n"
      "  - {name: ball, type: sphere, radius: 0.3, pose: {position: [2.4, 0.1, 0.35]}}\n"
      "  - {name: wall, type: plane, pose: {position: [6, 0, 0], pitch_deg: -90}}\n");
  const SimFrame f = sim->render(0);
  // The camera pose the renderer used equals the chain written in the file.
  const auto rpy = [](double r, double p, double y) {
    const cv::Matx33d rx(1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r));
    const cv::Matx33d ry(std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p));
    const cv::Matx33d rz(std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1);
    return rz * ry * rx;
  };
  const cv::Matx33d body = rpy(0, -5 * kDeg, 20 * kDeg);
  const cv::Matx33d view_from_optical(0, 0, 1, -1, 0, 0, 0, -1, 0);
  const cv::Matx33d expected_r = body * rpy(4 * kDeg, 0, -10 * kDeg) * view_from_optical;
  const cv::Vec3d expected_t = body * cv::Vec3d(0.05, 0.02, 0.1) + cv::Vec3d(0.3, -0.2, 0.1);
  const auto& cam = f.truth.camera_to_world[0];
  EXPECT_LT(cv::norm(cam.rotation - expected_r, cv::NORM_INF), 1e-12);
  EXPECT_LT(cv::norm(cam.translation - expected_t), 1e-12);

  const CameraModel& m = sim->scene().cameras[0].model;
  const cv::Mat& depth = f.views[0].depth;
  const cv::Mat& keys = f.views[0].keys;
  const cv::Vec3d centre(2.4, 0.1, 0.35);
  int checked = 0;
  double worst = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      if (object_of_key(keys.at<std::int32_t>(v, u)) != 0) continue;
      double x = 0, y = 0;
      ASSERT_TRUE(m.pixel_to_ray(u, v, x, y));
      const cv::Vec3d ray_optical = cv::normalize(cv::Vec3d(x, y, 1));
      const double s = sim_test::ray_sphere_distance(cam.translation, cam.rotation * ray_optical, centre, 0.3);
      ASSERT_FALSE(std::isnan(s)) << u << "," << v << " is labelled ball but its ray misses it";
      const double z = s * ray_optical[2];
      worst = std::max(worst, std::abs(depth.at<float>(v, u) - z) / z);
      ++checked;
    }
  EXPECT_GT(checked, 500);
  EXPECT_LT(worst, 2e-7) << "float depth vs double analytic z-depth";
}

TEST(Render, CameraConventions) {
  // A camera yawed 90 deg looks along world +y; image right is world +x, image down is world -z.
  auto sim = simulator(
      "background: black\n"
      "rig:\n"
      "  cameras: [{name: c, mono: true, pose: {yaw_deg: 90},\n"
      "             intrinsics: {fx: 100, fy: 100, cx: 49.5, cy: 49.5, width: 100, height: 100}}]\n"
      "objects:\n"
      "  - {name: ahead, type: sphere, radius: 0.1, pose: {position: [0, 3, 0]}, material: {color: white, lit: false}}\n"
      "  - {name: right_low, type: sphere, radius: 0.1, pose: {position: [1, 3, -1]}, material: {color: white, lit: false}}\n");
  const SimFrame f = sim->render(0);
  const auto& ahead = *f.truth.objects[0].center_px[0];
  const auto& right_low = *f.truth.objects[1].center_px[0];
  EXPECT_NEAR(ahead.x, 49.5, 1e-9);
  EXPECT_NEAR(ahead.y, 49.5, 1e-9);
  EXPECT_NEAR(right_low.x, 49.5 + 100.0 / 3, 1e-9);
  EXPECT_NEAR(right_low.y, 49.5 + 100.0 / 3, 1e-9);
  EXPECT_EQ(f.views[0].image.at<std::uint8_t>(49, 49), 255);
  EXPECT_EQ(f.views[0].image.at<std::uint8_t>(83, 83), 255);
  EXPECT_EQ(f.views[0].image.at<std::uint8_t>(83, 16), 0);
}

TEST(Render, DisparityIsFocalTimesBaselineOverDepth) {
  auto sim = simulator(sim_test::stereo_rig(300, 160, 120, 0.1) +
                       "objects:\n"
                       "  - {name: ball, type: sphere, radius: 0.15, pose: {position: [1.2, 0.05, 0.02]},\n"
                       "     material: {texture: {type: noise}}}\n"
                       "  - {name: wall, type: plane, pose: {position: [2, 0, 0], pitch_deg: -90},\n"
                       "     material: {texture: {type: checker_noise, size: 0.05}}}\n");
  const SimFrame f = sim->render(0);
  ASSERT_EQ(f.disparities.size(), 1u);
  const cv::Mat& disparity = f.disparities[0];
  const cv::Mat& depth = f.views[0].depth;
  const cv::Mat& keys = f.views[0].keys;
  const auto& left = f.truth.camera_to_world[0];
  const auto& right = f.truth.camera_to_world[1];
  const visionpipe::RigidTransform left_to_right = right.inverse().compose(left);
  const CameraModel& m = sim->scene().cameras[0].model;
  int wall = 0, ball = 0, matched = 0;
  for (int v = 0; v < disparity.rows; ++v)
    for (int u = 0; u < disparity.cols; ++u) {
      const float d = disparity.at<float>(v, u);
      const float z = depth.at<float>(v, u);
      ASSERT_TRUE(Disparity::is_valid(d));
      const int object = object_of_key(keys.at<std::int32_t>(v, u));
      if (object == 1) {
        EXPECT_NEAR(d, 300 * 0.1 / 2.0, 1e-5) << "the wall is 2 m away everywhere";
        ++wall;
      } else {
        ASSERT_EQ(object, 0);
        EXPECT_NEAR(d, 30.0 / z, 1e-5 * d);
        ++ball;
        // The surface point seen at (u, v) appears in the right view at (u - d, v).
        const cv::Vec3d p_left((u - m.cx) / m.fx * z, (v - m.cy) / m.fy * z, z);
        const cv::Vec3d p_right = apply(left_to_right, p_left);
        EXPECT_NEAR(m.fx * p_right[0] / p_right[2] + m.cx, u - d, 2e-4);
        EXPECT_NEAR(m.fy * p_right[1] / p_right[2] + m.cy, v, 2e-4);
        const int ur = static_cast<int>(std::lround(u - d));
        if (ur >= 0 && object_of_key(f.views[1].keys.at<std::int32_t>(v, ur)) == 0) ++matched;
      }
    }
  EXPECT_GT(wall, 1000);
  EXPECT_GT(ball, 1000);
  EXPECT_GT(matched, ball * 9 / 10) << "the right view sees the ball where the disparity says";
}

TEST(Render, NoSurfaceMeansZeroDepthAndInvalidDisparity) {
  auto sim = simulator(sim_test::stereo_rig() + "objects:\n  - {name: ball, type: sphere, radius: 0.1, pose: {position: [1, 0, 0]}}\n");
  const SimFrame f = sim->render(0);
  EXPECT_EQ(f.views[0].depth.at<float>(0, 0), 0.0f);
  EXPECT_FALSE(Disparity::is_valid(f.disparities[0].at<float>(0, 0)));
  EXPECT_EQ(f.disparities[0].at<float>(0, 0), Disparity::kInvalid);
  EXPECT_GT(f.views[0].depth.at<float>(60, 80), 0.0f);
}

const std::string kBusyScene =
    "seed: 9\n"
    "photometric:\n"
    "  noise_sigma: 3\n"
    "  blur_sigma: 0.8\n"
    "  underwater: {attenuation: [0.5, 0.1, 0.05]}\n"
    "  through_glass: true\n"
    "rig:\n"
    "  trajectory: {type: circle, center: [0, 0, 0], radius: 0.1, period_s: 2}\n"
    "  cameras:\n"
    "    - {name: a, intrinsics: {fx: 120, fy: 120, cx: 63.5, cy: 47.5, width: 128, height: 96}, distortion: {k1: -0.15, p1: 0.002}}\n"
    "    - {name: b, intrinsics: {fx: 120, fy: 120, cx: 63.5, cy: 47.5, width: 128, height: 96}, pose: {position: [0, -0.1, 0]}, gain: 1.1, mono: true}\n"
    "objects:\n"
    "  - {name: ball, type: sphere, radius: 0.3, pose: {position: [2, 0.2, 0]},\n"
    "     material: {texture: {type: noise, octaves: 4}, marks: [{direction: [-1, 0, 0], angle_deg: 30, color: red}]}}\n"
    "  - {name: crate, type: box, size: [0.4, 0.4, 0.4], pose: {position: [2.5, -0.6, -0.2], yaw_deg: 30},\n"
    "     material: {texture: {type: checker, size: 0.1}}}\n"
    "  - {name: can, type: cylinder, radius: 0.1, height: 0.3, pose: {position: [1.5, -0.3, 0.3]}}\n"
    "  - {name: floor, type: plane, pose: {position: [0, 0, -0.5]}, material: {texture: {type: checker_noise, size: 0.2}}}\n";

TEST(Render, BitIdenticalForOneAndTwoThreads) {
  const int threads_before = cv::getNumThreads();
  std::vector<SimFrame> runs;
  for (int threads : {1, 2}) {
    cv::setNumThreads(threads);
    auto sim = simulator(kBusyScene);
    runs.push_back(sim->render(3));
  }
  cv::setNumThreads(threads_before);
  ASSERT_EQ(runs[0].views.size(), 2u);
  for (size_t c = 0; c < 2; ++c) {
    EXPECT_TRUE(same_bytes(runs[0].views[c].image, runs[1].views[c].image)) << "camera " << c;
    EXPECT_TRUE(same_bytes(runs[0].views[c].depth, runs[1].views[c].depth)) << "camera " << c;
    EXPECT_TRUE(same_bytes(runs[0].views[c].keys, runs[1].views[c].keys)) << "camera " << c;
  }
  EXPECT_GT(runs[0].views[0].antialiased_pixels, 0);
}

TEST(Render, SeedChangesNoiseNotGeometry) {
  auto a = std::make_unique<Simulator>(parse_scene(kBusyScene, "t.yaml"), RenderSettings{});
  auto b = std::make_unique<Simulator>(parse_scene(kBusyScene, "t.yaml"), RenderSettings{}, 10);
  const SimFrame fa = a->render(1), fa2 = a->render(1), fb = b->render(1);
  EXPECT_TRUE(same_bytes(fa.views[0].image, fa2.views[0].image)) << "same frame, same seed: same pixels";
  EXPECT_FALSE(same_bytes(fa.views[0].image, fb.views[0].image)) << "another seed: other noise";
  EXPECT_TRUE(same_bytes(fa.views[0].depth, fb.views[0].depth));
  const SimFrame next = a->render(2);
  EXPECT_FALSE(same_bytes(fa.views[0].depth, next.views[0].depth)) << "the rig moves";
}

std::string one_ball(const std::string& photometric, const std::string& camera_extra = "") {
  return "background: black\n" + photometric +
         "rig:\n"
         "  cameras: [{name: c, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 31.5, width: 64, height: 64}" +
         camera_extra +
         "}]\n"
         "objects:\n"
         "  - {name: near, type: box, size: [0.1, 4, 4], pose: {position: [1, 0, 0]}, material: {color: [200, 200, 200], lit: false}}\n";
}

cv::Scalar mean_of(const std::string& yaml) { return cv::mean(simulator(yaml)->render(0).views[0].image); }

TEST(Render, PhotometricOptions) {
  const cv::Scalar clean = mean_of(one_ball(""));
  EXPECT_NEAR(clean[0], 200, 0.6);
  // Noise: the standard deviation of the difference is sigma.
  {
    const cv::Mat noisy = simulator(one_ball("photometric: {noise_sigma: 4}\n"))->render(0).views[0].image;
    cv::Mat diff;
    cv::Mat(noisy).convertTo(diff, CV_64F);
    cv::Scalar mean, stddev;
    cv::meanStdDev(diff.reshape(1), mean, stddev);
    EXPECT_NEAR(stddev[0], 4.0, 0.3);
    EXPECT_NEAR(mean[0], 200, 0.3);
  }
  // Underwater: red is attenuated most, and the veiling light is mixed in.
  {
    const cv::Mat wet =
        simulator(one_ball("photometric: {underwater: {attenuation: [1.0, 0.1, 0.05], water_color: [0, 0, 0]}}\n"))
            ->render(0).views[0].image;
    // B G R order; at the centre pixel the surface is 0.95 m away.
    const cv::Vec3b centre = wet.at<cv::Vec3b>(31, 31);
    const double distance = 0.95 * std::sqrt(1 + 2 * 0.005 * 0.005);
    EXPECT_NEAR(centre[2], 200 * std::exp(-1.0 * distance), 0.6);
    EXPECT_NEAR(centre[1], 200 * std::exp(-0.1 * distance), 0.6);
    EXPECT_NEAR(centre[0], 200 * std::exp(-0.05 * distance), 0.6);
  }
  // The glass port: transmittance and a veiling reflection.
  {
    const cv::Scalar glass = mean_of(one_ball("photometric: {through_glass: {transmittance: 0.5, tint: white, reflection: 0.1}}\n"));
    EXPECT_NEAR(glass[1], 200 * 0.5 + 25.5, 0.6);
  }
  // Camera gain and bias, mono output.
  {
    const cv::Mat grey = simulator(one_ball("", ", gain: 1.2, bias: -10, mono: true"))->render(0).views[0].image;
    EXPECT_EQ(grey.type(), CV_8UC1);
    EXPECT_NEAR(cv::mean(grey)[0], 200 * 1.2 - 10, 0.6);
  }
}

TEST(Render, AntialiasingBlendsEdgesOnlyAndNeverTouchesDepth) {
  const std::string scene = disc_scene("");
  RenderSettings off, edges;
  off.antialias = RenderSettings::Antialias::kOff;
  const SimFrame a = simulator(scene, off)->render(0), b = simulator(scene, edges)->render(0);
  EXPECT_TRUE(same_bytes(a.views[0].depth, b.views[0].depth));
  int grey_off = 0, grey_edges = 0, changed_inside = 0;
  for (int v = 0; v < 160; ++v)
    for (int u = 0; u < 200; ++u) {
      const int x = a.views[0].image.at<std::uint8_t>(v, u), y = b.views[0].image.at<std::uint8_t>(v, u);
      grey_off += x != 0 && x != 255;
      grey_edges += y != 0 && y != 255;
      const auto& k = a.views[0].keys;
      const std::int32_t key = k.at<std::int32_t>(v, u);
      const bool interior = v > 0 && u > 0 && v < 159 && u < 199 && k.at<std::int32_t>(v - 1, u) == key &&
                            k.at<std::int32_t>(v + 1, u) == key && k.at<std::int32_t>(v, u - 1) == key &&
                            k.at<std::int32_t>(v, u + 1) == key;
      changed_inside += interior && x != y;
    }
  EXPECT_EQ(grey_off, 0) << "without anti-aliasing a flat white disc on black has no grey pixels";
  EXPECT_GT(grey_edges, 20);
  EXPECT_EQ(changed_inside, 0);
  EXPECT_GT(b.views[0].antialiased_pixels, 0);
  EXPECT_EQ(a.views[0].antialiased_pixels, 0);
}

TEST(Render, BoxesImuAndPressure) {
  auto sim = simulator(
      "fps: 10\n"
      "water: {surface_z: 1.0}\n"
      "rig:\n"
      "  trajectory: {type: circle, center: [0, 0, -1], radius: 2, period_s: 8, facing: tangent}\n"
      "  cameras: [{name: c, intrinsics: {fx: 100, fy: 100, cx: 31.5, cy: 31.5, width: 64, height: 64}}]\n"
      "objects:\n"
      "  - {name: marker, type: sphere, radius: 0.3, mount: body, pose: {position: [3, 0, 0]}}\n");
  const SimFrame f = sim->render(5);
  // The sphere rides with the body, 3 m straight ahead: centred, box from its visible pixels.
  const auto& o = f.truth.objects.at(0);
  EXPECT_NEAR(o.position_body.x, 3.0, 1e-12);
  ASSERT_TRUE(o.box[0]);
  const cv::Rect2d box = *o.box[0];
  EXPECT_NEAR(box.x + box.width / 2, 31.5, 0.51);
  EXPECT_NEAR(box.width, 2 * 100 * std::tan(std::asin(0.3 / 3)), 1.01);
  int count = 0;
  for (int v = 0; v < 64; ++v)
    for (int u = 0; u < 64; ++u) count += object_of_key(f.views[0].keys.at<std::int32_t>(v, u)) == 0;
  EXPECT_EQ(o.visible_pixels[0], count);
  // IMU: constant yaw rate 2 pi / 8 s about z, centripetal acceleration v^2 / r towards the centre
  // (body +y, to the left, when moving counter-clockwise with x along the motion), gravity on +z.
  const double rate = 2 * M_PI / 8;
  EXPECT_NEAR(f.truth.imu.angular_velocity[2], rate, 1e-6);
  EXPECT_NEAR(f.truth.imu.angular_velocity[0], 0, 1e-9);
  EXPECT_NEAR(f.truth.imu.linear_acceleration[1], rate * rate * 2, 1e-3);
  EXPECT_NEAR(f.truth.imu.linear_acceleration[2], 9.80665, 1e-6);
  EXPECT_NEAR(f.truth.imu.yaw, std::remainder(rate * 0.5 + M_PI / 2, 2 * M_PI), 1e-9);
  // 2 m below the surface.
  EXPECT_TRUE(f.truth.underwater);
  EXPECT_NEAR(f.truth.water_depth_m, 2.0, 1e-12);
  EXPECT_NEAR(f.truth.pressure_pa, 101325 + 1000 * 9.80665 * 2, 1e-6);
}

}  // namespace

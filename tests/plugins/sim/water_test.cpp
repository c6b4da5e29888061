// sim.scene's water: the flat port's refraction against Snell's law (a known point on the right
// pixel, above and below the surface in one run), the underwater look applied below the surface
// only, the pressure sensor as a stream at its own rate, and the water block's mistakes.
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "../stage_test_support.hpp"
#include "scene.hpp"
#include "sim_test_util.hpp"
#include "simulator.hpp"

namespace {

using namespace visionpipe::sim;

// Intensity-weighted centroid of a grey image on a black background.
cv::Point2d centroid(const cv::Mat& grey) {
  double sum = 0, su = 0, sv = 0;
  for (int v = 0; v < grey.rows; ++v)
    for (int u = 0; u < grey.cols; ++u) {
      const double w = grey.at<std::uint8_t>(v, u);
      sum += w, su += w * u, sv += w * v;
    }
  return {su / sum, sv / sum};
}

// A camera looking along +x at a small white dot riding with it 2 m ahead, 0.9 m left and 0.5 m
// up: 27.2 deg off the axis in water, 37.5 deg in air behind a flat port.
std::string dot_scene(const std::string& water, const std::string& rig_pose) {
  return "background: black\n"
         "frames: 2\n" + water +
         "rig:\n" + rig_pose +
         "  cameras:\n"
         "    - {name: cam, mono: true, intrinsics: {fx: 250, fy: 250, cx: 199.5, cy: 149.5, width: 400, height: 300}}\n"
         "objects:\n"
         "  - {name: dot, type: sphere, radius: 0.004, mount: body, pose: {position: [2.0, 0.9, 0.5]},\n"
         "     material: {color: white, lit: false}}\n";
}

// The pixel of optical-frame point c: through a flat port in water of index n (n = 1: in air).
cv::Point2d through_port(const cv::Vec3d& c, double n) {
  const double r = std::hypot(c[0], c[1]);
  const double tan_w = r / c[2];
  const double sin_a = n * std::sin(std::atan(tan_w));
  const double tan_a = sin_a / std::sqrt(1 - sin_a * sin_a);
  return {199.5 + 250 * tan_a * c[0] / r, 149.5 + 250 * tan_a * c[1] / r};
}

}  // namespace

TEST(SimWater, FlatPortBendsRaysBelowTheSurfaceOnly) {
  RenderSettings exact;
  exact.antialias = RenderSettings::Antialias::kAll;
  exact.samples = 8;
  // Frame 0 at z = +0.5 (in air), frame 1 at z = -0.5 (under water); the dot rides with the body.
  const Scene scene = parse_scene(
      dot_scene("water: {surface_z: 0, flat_port_refraction: true, refractive_index: 1.333}\n",
                "  trajectory: {type: waypoints, points: [[0, 0, 0.5], [0, 0, -0.5]]}\n"),
      "water-test.yaml");
  Simulator sim(scene, exact);
  // Optical frame (x right, y down, z forward) of the dot: (-0.9, -0.5, 2).
  const cv::Vec3d c(-0.9, -0.5, 2.0);
  const cv::Point2d air = centroid(sim.render(0).views[0].image);
  const cv::Point2d water = centroid(sim.render(1).views[0].image);
  const cv::Point2d expected_air = through_port(c, 1.0), expected_water = through_port(c, 1.333);
  // The dot's image is 2 px across: its centroid is its centre's image to 0.05 px.
  EXPECT_NEAR(air.x, expected_air.x, 0.05);
  EXPECT_NEAR(air.y, expected_air.y, 0.05);
  EXPECT_NEAR(water.x, expected_water.x, 0.05);
  EXPECT_NEAR(water.y, expected_water.y, 0.05);
  // The port pushes the dot outwards, by 63 px here (128.7 -> 191.8 px from the centre).
  EXPECT_GT(cv::norm(water - air), 60);
  // Depth stays the z-depth of the hit point, refraction or not.
  const cv::Mat depth = sim.render(1).views[0].depth;
  const cv::Point pixel(static_cast<int>(std::lround(water.x)), static_cast<int>(std::lround(water.y)));
  EXPECT_NEAR(depth.at<float>(pixel), 2.0 - 0.004, 0.004);
}

TEST(SimWater, UnderwaterLookBelowTheSurfaceOnlyWhenAsked) {
  const std::string rig = "  trajectory: {type: waypoints, points: [[0, 0, 0.5], [0, 0, -0.5]]}\n";
  const std::string look = "photometric: {underwater: {water_color: [0, 80, 100]}}\n";
  for (const bool below_only : {true, false}) {
    SCOPED_TRACE(below_only);
    const Scene scene = parse_scene(
        look + dot_scene(std::string("water: {surface_z: 0, underwater_look: ") +
                             (below_only ? "below_surface" : "everywhere") + "}\n",
                         rig),
        "water-test.yaml");
    Simulator sim(scene, {});
    // Background pixels: black in air, the water's colour (green 80 -> grey 0.587 * 80 + ...) under water.
    const double above = sim.render(0).views[0].image.at<std::uint8_t>(10, 10);
    const double below = sim.render(1).views[0].image.at<std::uint8_t>(10, 10);
    EXPECT_GT(below, 40);
    if (below_only)
      EXPECT_EQ(above, 0);
    else
      EXPECT_EQ(above, below);
  }
}

TEST(SimWater, PressureIsAStreamAtItsOwnRate) {
  vp_test::ScratchDir dir;
  // 10 frames a second for 1 s; the body sinks from 0.5 m above the surface to 0.5 m below it;
  // the sensor reads 25 times a second with 100 Pa of noise.
  vp_test::write_text(dir / "scene.yaml",
                      "fps: 10\nframes: 11\n"
                      "water: {surface_z: 0, pressure: {rate_hz: 25, noise_pa: 100}}\n"
                      "rig:\n"
                      "  trajectory: {type: waypoints, points: [{t: 0, position: [0, 0, 0.5]}, {t: 1, position: [0, 0, -0.5]}]}\n"
                      "  cameras: [{name: c, intrinsics: {fx: 50, fy: 50, cx: 7.5, cy: 7.5, width: 16, height: 16}}]\n");
  auto h = vp_test::make_stage("stage: sim.scene\nparams: {scene: scene.yaml}\n", dir.path());
  int calls = 0;
  while (h.run_frame()) ++calls;
  // Readings at 0, 40, ..., 1000 ms (26); frames at 0, 100, ..., 1000 ms, 6 of them (0, 200, ...) coincide.
  EXPECT_EQ(calls, 26 + 11 - 6);
  const auto readings = h.outputs_as<visionpipe::Scalar>("pressure");
  ASSERT_EQ(readings.size(), 26u);
  const auto& packets = h.outputs("pressure");
  std::vector<double> noise;
  for (size_t j = 0; j < readings.size(); ++j) {
    EXPECT_EQ(packets[j].timestamp_ns(), static_cast<std::int64_t>(j) * 40'000'000);
    EXPECT_EQ(readings[j]->unit, "bar");
    const double t = j * 0.04, depth = std::max(0.0, t - 0.5);  // sinks 1 m/s, under at 0.5 s
    noise.push_back(readings[j]->value * 1e5 - (101325 + 1000 * 9.80665 * depth));
  }
  const double mean = std::accumulate(noise.begin(), noise.end(), 0.0) / noise.size();
  double var = 0;
  for (double e : noise) var += (e - mean) * (e - mean);
  const double sigma = std::sqrt(var / (noise.size() - 1));
  // 26 draws of N(0, 100 Pa): the mean within 3 sigma/sqrt(26) = 59 Pa, sigma within 50-150 Pa.
  EXPECT_LT(std::abs(mean), 59);
  EXPECT_GT(sigma, 50);
  EXPECT_LT(sigma, 150);
  h.close();
  EXPECT_EQ(h.metrics().values.at("pressure_samples_count"), 26);
}

TEST(SimWater, BadWaterKeysNameTheLine) {
  const auto message = [](const std::string& water) {
    return vp_test::error_of([&] { parse_scene("frames: 1\n" + water + sim_test::stereo_rig(), "water-test.yaml"); });
  };
  const std::string look = message("water: {underwater_look: sometimes}\n");
  EXPECT_NE(look.find("water-test.yaml:2"), std::string::npos) << look;
  EXPECT_NE(look.find("below_surface"), std::string::npos) << look;
  EXPECT_NE(message("water: {pressure: {noise_pa: 5}}\n").find("rate_hz"), std::string::npos);
  EXPECT_NE(message("water: {refractive_index: 0.5}\n").find("refractive_index"), std::string::npos);
  EXPECT_NE(message("water: {flat_port: true}\n").find("flat_port"), std::string::npos);
}

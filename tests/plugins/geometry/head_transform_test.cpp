// geometry.head_transform through the one-stage harness: the service-robot paper's worked example
// (Eqs. 7-8), the signs of tilt and pan on points whose place is known by construction, the offset
// turning with the pan, radians, and the errors (a reading's unit, an encoder fault, parameters).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <visionpipe/packet.hpp>

#include "../stage_test_support.hpp"
#include "head_kinematics.hpp"

namespace {

using namespace vp_test;
using visionpipe::Packet;
using visionpipe::RigidTransform;
using visionpipe::Scalar;
using visionpipe::geometry::head_camera_to_head;

const std::string kFrames =
    "frames:\n"
    "  - {child: head, parent: body, translation: [0.13, 0, 1.20], rpy_deg: [-90, 0, -90]}\n"
    "  - {child: head_left, parent: head, dynamic: true}\n";

std::string stage_yaml(const std::string& params) {
  return kFrames + "stage: geometry.head_transform\nparams: " + params + "\n";
}

// The transform the stage emits for one pair of readings.
RigidTransform transform_for(Scalar pan, Scalar tilt, const std::string& params = "{camera_frame: head_left, head_frame: head}") {
  ScratchDir dir;
  auto h = make_stage(stage_yaml(params), dir.path());
  h.push("pan", Packet::make(pan, 0, 0));
  h.push("tilt", Packet::make(tilt, 0, 0));
  h.run_frame();
  const auto out = h.outputs_as<RigidTransform>("transform");
  EXPECT_EQ(out.size(), 1u);
  return out.empty() ? RigidTransform{} : *out.back();
}

void expect_point(const cv::Point3d& got, const cv::Point3d& want, double tolerance) {
  EXPECT_NEAR(got.x, want.x, tolerance);
  EXPECT_NEAR(got.y, want.y, tolerance);
  EXPECT_NEAR(got.z, want.z, tolerance);
}

}  // namespace

TEST(HeadTransform, ThePapersWorkedExample) {
  // Section 4: the mark at [1.4 0.2 118.9] cm in the binocular frame, alpha = 45 deg, theta = 0;
  // the paper prints [-4.6 88.5 83.9]. x' and z' agree to its one decimal; y' is 84.2 (the
  // point's length is kept by a rotation: sqrt(0.2^2 + 118.9^2) = sqrt(84.2^2 + 83.9^2), while
  // 88.5 would lengthen it by 3 cm).
  const RigidTransform t = head_camera_to_head(45 * M_PI / 180, 0, {-6, 0, 0});
  const cv::Point3d p = t.apply({1.4, 0.2, 118.9});
  EXPECT_NEAR(p.x, -4.6, 0.05);
  EXPECT_NEAR(p.z, 83.9, 0.05);
  EXPECT_NEAR(p.y, 84.2, 0.05);
}

TEST(HeadTransform, TiltLooksDownPanTurnsLeftTheOffsetTurnsWithThePan) {
  const double d = 1.5;
  // At rest: the camera is the head frame shifted 6 cm along -x.
  RigidTransform t = transform_for({0, "deg"}, {0, "deg"});
  EXPECT_EQ(t.from_frame, "head_left");
  EXPECT_EQ(t.to_frame, "head");
  expect_point(t.apply({0, 0, d}), {-0.06, 0, d}, 1e-12);
  // Looking 30 deg down: a point on the optical axis is below (+y) and ahead.
  t = transform_for({0, "deg"}, {30, "deg"});
  expect_point(t.apply({0, 0, d}), {-0.06, d * 0.5, d * std::sqrt(3) / 2}, 1e-12);
  // Pan 90 deg left: the axis points to -x, and the left camera has gone behind the neck (-z).
  t = transform_for({90, "deg"}, {0, "deg"});
  expect_point(t.apply({0, 0, d}), {-d, 0, -0.06}, 1e-12);
  // Both, in radians, unit-less readings: tilt first (about the camera's x), then the pan.
  t = transform_for({M_PI / 2, ""}, {M_PI / 6, ""}, "{camera_frame: head_left, head_frame: head, angle_unit: rad}");
  expect_point(t.apply({0, 0, d}), {-d * std::sqrt(3) / 2, d * 0.5, -0.06}, 1e-12);
  // The point on the camera's x axis stays on the tilt axis, whatever the tilt.
  t = transform_for({0, "deg"}, {-40, "deg"}, "{camera_frame: head_left, head_frame: head, offset_m: [0.06, 0.01, 0]}");
  expect_point(t.apply({0.2, 0, 0}), {0.26, 0.01, 0}, 1e-12);
}

TEST(HeadTransform, CountsAndLargestAngles) {
  ScratchDir dir;
  auto h = make_stage(stage_yaml("{camera_frame: head_left, head_frame: head}"), dir.path());
  const double pans[] = {10, -35, 5}, tilts[] = {20, 31, -12};
  for (int k = 0; k < 3; ++k) {
    h.push("pan", Packet::make(Scalar{pans[k], "deg"}, static_cast<std::uint64_t>(k), k * 50'000'000LL));
    h.push("tilt", Packet::make(Scalar{tilts[k], "deg"}, static_cast<std::uint64_t>(k), k * 50'000'000LL));
    h.run_frame();
  }
  h.close();
  const auto m = h.metrics();
  EXPECT_EQ(m.values.at("transforms_count"), 3);
  EXPECT_EQ(m.values.at("max_abs_pan_deg"), 35);
  EXPECT_EQ(m.values.at("max_abs_tilt_deg"), 31);
}

TEST(HeadTransform, ErrorsNameTheFrameAndTheKey) {
  ScratchDir dir;
  const std::string ok = "{camera_frame: head_left, head_frame: head, max_tilt_deg: 60}";
  struct Reading {
    Scalar pan, tilt;
    const char* expected;
  };
  const Reading bad[] = {
      {{0, "rad"}, {0, "deg"}, "the pan reading is in 'rad' but angle_unit is 'deg'"},
      {{0, "deg"}, {61, "deg"}, "the tilt reading 61 deg is beyond max_tilt_deg 60"},
      {{std::numeric_limits<double>::quiet_NaN(), "deg"}, {0, "deg"}, "the pan reading is not a number"},
  };
  for (const auto& r : bad) {
    SCOPED_TRACE(r.expected);
    auto h = make_stage(stage_yaml(ok), dir.path());
    h.push("pan", Packet::make(r.pan, 0, 0));
    h.push("tilt", Packet::make(r.tilt, 0, 0));
    const std::string m = error_of([&] { h.run_frame(); });
    EXPECT_NE(m.find("frame 0"), std::string::npos) << m;
    EXPECT_NE(m.find(r.expected), std::string::npos) << m;
  }
  const std::pair<std::string, std::string> bad_params[] = {
      {"{head_frame: head}", "camera_frame"},
      {"{camera_frame: head_left, head_frame: head_left}", "head_frame"},
      {"{camera_frame: head_left, head_frame: neck}", "neck"},
      {"{camera_frame: head_left, head_frame: head, offset_m: [-0.06, 0]}", "offset_m"},
      {"{camera_frame: head_left, head_frame: head, max_tilt_deg: 100}", "max_tilt_deg"},
      {"{camera_frame: head_left, head_frame: head, max_pan_deg: -1}", "max_pan_deg"},
      {"{camera_frame: head_left, head_frame: head, angle_unit: grad}", "angle_unit"},
  };
  for (const auto& [params, key] : bad_params) {
    SCOPED_TRACE(params);
    // An init-capture: clang 14 (the sanitizer build) cannot capture a structured binding.
    const std::string m = error_of([&, yaml = stage_yaml(params)] { make_stage(yaml, dir.path()); });
    EXPECT_NE(m.find(key), std::string::npos) << m;
  }
}

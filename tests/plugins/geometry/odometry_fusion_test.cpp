// geometry.odometry_fusion through the one-stage harness: a robot driving an arc, its odometry
// rotated and shifted from the room (it starts at the identity) with a 2 % scale error, fixes at
// 10 Hz with a 1.5 s gap (the mark hidden): the heading offset is found, the position follows the
// fixes, bridges the gap on odometry and comes back; the rigid fit alone; errors.
#include <gtest/gtest.h>

#include <cmath>
#include <deque>

#include <visionpipe/packet.hpp>

#include "../stage_test_support.hpp"
#include "planar_fit.hpp"

namespace {

using namespace vp_test;
using visionpipe::Packet;
using visionpipe::Points3D;
using visionpipe::RigidTransform;
using visionpipe::geometry::fit_planar;
using visionpipe::geometry::PlanarTransform;

constexpr double kRate = 50;  // odometry samples per second

// The true path: an arc of radius 2 m at 0.3 m/s from (1, 1) heading 30 deg.
struct Planar {
  double x, y, yaw;
};
Planar truth_at(double t) {
  const double r = 2.0, w = 0.3 / r, yaw0 = 30 * M_PI / 180;
  const double yaw = yaw0 + w * t;
  return {1.0 + r * (std::sin(yaw) - std::sin(yaw0)), 1.0 - r * (std::cos(yaw) - std::cos(yaw0)), yaw};
}

// The odometry of that path: relative to the start, lengths 2 % long.
RigidTransform odometry_at(double t) {
  const Planar a = truth_at(0), b = truth_at(t);
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double dx = b.x - a.x, dy = b.y - a.y;
  RigidTransform o;
  o.from_frame = "body";
  o.to_frame = "odom";
  const double yaw = b.yaw - a.yaw;
  o.rotation = cv::Matx33d(std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1);
  o.translation = {1.02 * (c * dx + s * dy), 1.02 * (-s * dx + c * dy), 0};
  return o;
}

Points3D fix_at(double t, const std::string& frame = "world") {
  const Planar p = truth_at(t);
  Points3D f;
  f.frame = frame;
  f.points.push_back({p.x, p.y, 1.273});
  f.ids.push_back(2);
  return f;
}

std::int64_t ns(double t) { return static_cast<std::int64_t>(std::llround(t * 1e9)); }

}  // namespace

TEST(OdometryFusion, FindsTheHeadingFollowsTheFixesAndBridgesAGap) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.odometry_fusion\nparams: {target_frame: world, fix_id: 2, id: 2}\n", dir.path());
  const double first_fix = 0.5, gap_from = 4.0, gap_to = 5.5, end = 8.0;
  double worst_with_fixes = 0, worst_in_gap = 0, worst_after = 0;
  int emitted_before_fix = 0;
  for (int j = 0; j <= static_cast<int>(end * kRate); ++j) {
    const double t = j / kRate;
    h.push("odometry", Packet::make(odometry_at(t), static_cast<std::uint64_t>(j), ns(t)));
    const bool camera_frame = j % 5 == 0 && t >= first_fix && !(t > gap_from && t < gap_to);
    if (camera_frame) h.push("fixes", Packet::make(fix_at(t), static_cast<std::uint64_t>(j / 5), ns(t)));
    const size_t before = h.outputs("position").size();
    h.run_frame();
    if (h.outputs("position").size() == before) continue;
    if (t < first_fix) ++emitted_before_fix;
    const auto out = h.outputs_as<Points3D>("position").back();
    ASSERT_EQ(out->frame, "world");
    ASSERT_EQ(out->ids, std::vector<int>{2});
    const Planar p = truth_at(t);
    const double error = std::hypot(out->points[0].x - p.x, out->points[0].y - p.y);
    if (t > gap_from && t < gap_to) worst_in_gap = std::max(worst_in_gap, error);
    else if (t >= gap_to) worst_after = std::max(worst_after, error);
    else if (t >= first_fix + 2.0) worst_with_fixes = std::max(worst_with_fixes, error);
  }
  h.close();
  const auto m = h.metrics();
  std::cout << "[ figures  ] fusion: worst error with fixes " << 1000 * worst_with_fixes << " mm, in the 1.5 s gap "
            << 1000 * worst_in_gap << " mm, after it " << 1000 * worst_after << " mm; heading offset "
            << m.values.at("heading_offset_deg") << " deg\n";
  EXPECT_EQ(emitted_before_fix, 0) << "no position before the first fix";
  EXPECT_NEAR(m.values.at("heading_offset_deg"), 30.0, 1.0);
  // Once the heading is fitted (the path has spread over min_spread_m, after about 1.5 s): between
  // fixes 0.1 s apart the 2 % scale error moves the position by 0.6 mm at most.
  EXPECT_LT(worst_with_fixes, 0.002);
  // 1.5 s at 0.3 m/s on odometry alone: 2 % of 0.45 m plus the heading's share, about 1 cm.
  EXPECT_LT(worst_in_gap, 0.02);
  EXPECT_GT(worst_in_gap, worst_with_fixes) << "the gap rests on odometry alone";
  EXPECT_LT(worst_after, 0.002);
  EXPECT_NEAR(m.values.at("longest_gap_s"), 1.48, 1e-9) << "from the fix at 4.0 s to the sample before 5.5 s";
  EXPECT_EQ(m.values.at("fixes_too_old_count"), 0);
}

TEST(OdometryFusion, TheRigidFitRecoversAKnownTransform) {
  std::deque<cv::Vec2d> from, to;
  const double angle = -1.1;
  const cv::Vec2d shift(3.0, -2.0);
  for (int k = 0; k < 6; ++k) {
    const cv::Vec2d p(0.3 * k, 0.1 * k * k);
    from.push_back(p);
    to.push_back({std::cos(angle) * p[0] - std::sin(angle) * p[1] + shift[0],
                  std::sin(angle) * p[0] + std::cos(angle) * p[1] + shift[1]});
  }
  const PlanarTransform fitted = fit_planar(from, to, true, 0);
  EXPECT_NEAR(fitted.angle, angle, 1e-12);
  EXPECT_NEAR(fitted.shift[0], shift[0], 1e-12);
  EXPECT_NEAR(fitted.shift[1], shift[1], 1e-12);
  // Without the rotation the angle given is kept and the shift fits the centroids.
  const PlanarTransform shifted = fit_planar(from, to, false, angle);
  EXPECT_EQ(shifted.angle, angle);
  EXPECT_NEAR(shifted.shift[0], shift[0], 1e-12);
}

TEST(OdometryFusion, ErrorsNameTheFrameAndTheKey) {
  ScratchDir dir;
  auto h = make_stage("stage: geometry.odometry_fusion\nparams: {target_frame: world}\n", dir.path());
  h.push("odometry", Packet::make(odometry_at(0), 0, 0));
  h.push("fixes", Packet::make(fix_at(0, "ceiling"), 0, 0));
  std::string m = error_of([&] { h.run_frame(); });
  EXPECT_NE(m.find("frame 'ceiling'"), std::string::npos) << m;
  EXPECT_NE(m.find("target_frame is 'world'"), std::string::npos) << m;
  for (const std::string params : {"{}", "{target_frame: world, window: 0}", "{target_frame: world, min_spread_m: 0}",
                                   "{target_frame: world, fix_id: -2}"}) {
    SCOPED_TRACE(params);
    m = error_of([&] { make_stage("stage: geometry.odometry_fusion\nparams: " + params + "\n", dir.path()); });
    EXPECT_TRUE(m.find("target_frame") != std::string::npos || m.find("window") != std::string::npos ||
                m.find("min_spread_m") != std::string::npos || m.find("fix_id") != std::string::npos)
        << m;
  }
}

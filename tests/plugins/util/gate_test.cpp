// util.gate through the one-stage harness: open it passes the very packet (no copy), closed it holds
// every packet back, a runtime profile's reconfigure() opens and closes it between frames (counted),
// any packet type named by `type` passes, and its parameter mistakes are refused.
#include <gtest/gtest.h>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;
using visionpipe::Packet;
using visionpipe::Points3D;

Packet image_packet() { return Packet::make(Image{cv::Mat(4, 6, CV_8UC3, cv::Scalar(1, 2, 3)), "cam"}); }

}  // namespace

TEST(Gate, OpenPassesTheSamePacketClosedHoldsIt) {
  ScratchDir dir;
  auto h = make_stage("stage: util.gate\nparams: {type: image, open: true}\n", dir.path());
  const Packet in = image_packet();
  h.push("packets", in);
  h.run_frame();
  ASSERT_EQ(h.outputs("packets").size(), 1u);
  EXPECT_EQ(h.outputs("packets")[0].payload_address(), in.payload_address()) << "the payload was copied";

  auto closed = make_stage("stage: util.gate\nparams: {type: image, open: false}\n", dir.path());
  for (int frame = 0; frame < 3; ++frame) {
    closed.push("packets", image_packet());
    closed.run_frame();
  }
  EXPECT_TRUE(closed.outputs("packets").empty());
  closed.close();
  EXPECT_EQ(closed.metrics().values.at("held_count"), 3);
  EXPECT_EQ(closed.metrics().values.at("passed_count"), 0);
}

TEST(Gate, AProfileOpensAndClosesItBetweenFrames) {
  ScratchDir dir;
  auto h = make_stage("stage: util.gate\nparams: {type: points3d, open: false}\n", dir.path());
  // Frames 0-1 closed, 2-4 open, 5 closed again: what a profile switch does in a run.
  const std::vector<bool> open_at = {false, false, true, true, true, false};
  for (size_t frame = 0; frame < open_at.size(); ++frame) {
    if (frame > 0 && open_at[frame] != open_at[frame - 1])
      h.reconfigure(open_at[frame] ? "{open: true}" : "{open: false}");
    Points3D points;
    points.points = {{static_cast<double>(frame), 0, 0}};
    points.frame = "world";
    h.push("packets", Packet::make(points));
    h.run_frame();
  }
  const auto out = h.outputs_as<Points3D>("packets");
  ASSERT_EQ(out.size(), 3u);
  for (size_t k = 0; k < out.size(); ++k) EXPECT_EQ(out[k]->points[0].x, 2.0 + static_cast<double>(k));
  h.close();
  const auto m = h.metrics().values;
  EXPECT_EQ(m.at("passed_count"), 3);
  EXPECT_EQ(m.at("held_count"), 3);
  EXPECT_EQ(m.at("opened_count"), 1);
  EXPECT_EQ(m.at("closed_count"), 1);
}

TEST(Gate, RefusesBadParameters) {
  ScratchDir dir;
  EXPECT_NE(error_of([&] { make_stage("stage: util.gate\nparams: {type: ''}\n", dir.path()); }).find("type"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: util.gate\nparams: {open: maybe}\n", dir.path()); }).find("open"),
            std::string::npos);
  const std::string unknown = error_of([&] { make_stage("stage: util.gate\nparams: {type: nosuchtype}\n", dir.path()); });
  EXPECT_NE(unknown.find("nosuchtype"), std::string::npos) << unknown;
  // Only `open` may change between frames: the type is the ports' and fixed at validate.
  auto h = make_stage("stage: util.gate\nparams: {type: image}\n", dir.path());
  const std::string fixed = error_of([&] { h.reconfigure("{type: points3d}"); });
  EXPECT_NE(fixed.find("type"), std::string::npos) << fixed;
}

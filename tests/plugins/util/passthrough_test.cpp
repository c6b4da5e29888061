// util.passthrough through the one-stage harness: the very packet goes out that came in (the
// executor overhead benchmark relies on it costing nothing), and it takes no parameters.
#include <gtest/gtest.h>

#include "../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Image;
using visionpipe::Packet;

TEST(Passthrough, ForwardsTheSamePacketWithoutACopy) {
  ScratchDir dir;
  auto h = make_stage("stage: util.passthrough\n", dir.path());
  const cv::Mat pixels(4, 6, CV_8UC3, cv::Scalar(1, 2, 3));
  const Packet in = Packet::make(Image{pixels, "cam"});
  for (int frame = 0; frame < 3; ++frame) {
    h.push("image", in);
    h.run_frame();
  }
  const auto& out = h.outputs("image");
  ASSERT_EQ(out.size(), 3u);
  for (const Packet& p : out) {
    EXPECT_EQ(p.payload_address(), in.payload_address()) << "the payload was copied";
    EXPECT_EQ(p.as<Image>()->mat.data, pixels.data);
    EXPECT_EQ(p.as<Image>()->camera, "cam");
  }
}

TEST(Passthrough, RefusesAnyParameter) {
  ScratchDir dir;
  const std::string message = error_of([&] { make_stage("stage: util.passthrough\nparams: {gain: 2}\n", dir.path()); });
  EXPECT_NE(message.find("no parameter 'gain'"), std::string::npos) << message;
}

}  // namespace

// detect.fuse_regions (the service-robot paper's Eq. 6) on hand-made regions.
#include <gtest/gtest.h>

#include "../../stage_test_support.hpp"
#include "fuse_regions.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detection;
using visionpipe::Detections;

Detections regions(std::vector<cv::Rect2d> boxes, const std::string& camera = "head_left") {
  Detections d;
  d.camera = camera;
  d.image_size = {640, 480};
  for (size_t k = 0; k < boxes.size(); ++k) d.items.push_back(Detection{boxes[k], 1.0 + static_cast<double>(k), 8, "plate"});
  return d;
}

}  // namespace

// A: a plate (centre 100, 100), a white wall patch (centre 400, 60), a napkin (centre 300, 300);
// B: the plate 6 px off (centre 106, 92: 10 px away), the napkin 13 px off. epsilon 12 keeps the plate
// only; 14 the napkin too; the wall never (no B near it). Eq. 6's test is strict (< epsilon).
TEST(FuseRegions, KeepsTheColourRegionsTheShapeConfirms) {
  ScratchDir dir;
  const Detections a = regions({{50, 70, 100, 60}, {380, 40, 40, 40}, {280, 290, 40, 20}});
  const Detections b = regions({{56, 62, 100, 60}, {293, 290, 40, 20}});
  for (const auto& [epsilon, kept] : {std::pair{12.0, 1u}, {14.0, 2u}, {10.0, 0u}}) {
    SCOPED_TRACE(epsilon);
    auto h = make_stage("stage: detect.fuse_regions\nparams: {epsilon_px: " + std::to_string(epsilon) + "}\n", dir.path());
    h.push("a", a);
    h.push("b", b);
    h.run_frame();
    const auto out = h.outputs_as<Detections>("detections");
    ASSERT_EQ(out.size(), 1u);
    ASSERT_EQ(out[0]->items.size(), kept);
    EXPECT_EQ(out[0]->camera, "head_left");
    if (kept > 0) {
      EXPECT_EQ(out[0]->items[0].box, a.items[0].box) << "A's region as A gave it";
      EXPECT_EQ(out[0]->items[0].score, 1.0);
    }
    h.close();
    const auto m = h.metrics().values;
    EXPECT_EQ(m.at("kept_count"), kept);
    EXPECT_EQ(m.at("dropped_count"), 3 - kept);
    EXPECT_EQ(m.at("frames_with_region_count"), kept > 0 ? 1 : 0);
  }
  // Nothing in B: nothing kept; nothing in A: nothing to keep.
  EXPECT_TRUE(visionpipe::detect::FuseRegions::fuse(a, regions({}), 50).items.empty());
  EXPECT_TRUE(visionpipe::detect::FuseRegions::fuse(regions({}), b, 50).items.empty());
}

TEST(FuseRegions, BadParametersAndInputsAreRefused) {
  ScratchDir dir;
  EXPECT_NE(error_of([&] { make_stage("stage: detect.fuse_regions\nparams: {epsilon_px: -1}\n", dir.path()); }).find("epsilon_px"),
            std::string::npos);
  auto h = make_stage("stage: detect.fuse_regions\n", dir.path());
  h.push("a", regions({{0, 0, 10, 10}}));
  h.push("b", regions({{0, 0, 10, 10}}, "head_right"));
  const std::string camera = error_of([&] { h.run_frame(); });
  EXPECT_NE(camera.find("'head_left'"), std::string::npos) << camera;
  EXPECT_NE(camera.find("'head_right'"), std::string::npos) << camera;
  auto sized = make_stage("stage: detect.fuse_regions\n", dir.path());
  Detections small = regions({{0, 0, 10, 10}});
  small.image_size = {320, 240};
  sized.push("a", regions({{0, 0, 10, 10}}));
  sized.push("b", small);
  const std::string size = error_of([&] { sized.run_frame(); });
  EXPECT_NE(size.find("320x240"), std::string::npos) << size;
}

// detect.shape_match on frames sim.scene renders of the service-robot scene: the plate found at the
// table whatever the robot's heading (rotation search), nothing found elsewhere; bad parameters.
#include <gtest/gtest.h>

#include <cmath>
#include <optional>
#include <iostream>

#include <opencv2/imgcodecs.hpp>

#include "../../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Detections;

const fs::path kTemplate = fs::path(VISIONPIPE_SOURCE_DIR) / "share/templates/service_robot_plate.png";
const std::string kShape = "stage: detect.shape_match\nparams: {template: " + kTemplate.string() + ", label: 8, label_name: plate";

// The shipped service-robot scene with the robot parked at `pose` (one frame).
std::string parked_scene(const std::string& pose) {
  std::string scene = read_text(fs::path(VISIONPIPE_SOURCE_DIR) / "share/scenes/service_robot.yaml");
  const size_t from = scene.find("  trajectory:\n    type: waypoints");
  scene.replace(from, scene.find("  cameras:") - from, "  pose: " + pose + "\n");
  scene.replace(scene.find("frames: 50"), 10, "frames: 1");
  return scene;
}

cv::Point2d centre(const cv::Rect2d& b) { return {b.x + b.width / 2, b.y + b.height / 2}; }

// The renderer's box of the plate (object 8) in the left head camera.
std::optional<cv::Rect2d> plate_box(const Detections& truth) {
  for (const auto& d : truth.items)
    if (d.label == 8) return d.box;
  return std::nullopt;
}

}  // namespace

// The template is the plate cropped from the parked robot's view (share/templates/README.md); the
// robot parked elsewhere or turned by up to 8 deg sees it shifted, turned and scaled, and in another
// perspective. The match's box centre against the renderer's box centre: measured 2.5 px at most (the
// box of a turned template rectangle is not the box of the plate seen in perspective); bound 6 px.
// Turned by 15 deg the plate is not found (its perspective is too far from the template's): what
// is found is elsewhere (a false match, which the colour regions' fusion drops).
TEST(ShapeMatch, FindsThePlateAtTheTableWhateverTheHeading) {
  ScratchDir dir;
  double worst = 0;
  for (const char* pose : {"{position: [2.2, 2.0, 0]}", "{position: [2.3, 1.9, 0], yaw_deg: 8}",
                           "{position: [2.15, 2.05, 0], yaw_deg: 4}"}) {
    SCOPED_TRACE(pose);
    write_text(dir / "parked.yaml", parked_scene(pose));
    auto scene = make_stage("stage: sim.scene\nparams: {scene: parked.yaml}\n", dir.path());
    ASSERT_TRUE(scene.run_frame());
    auto h = make_stage(kShape + "}\n", dir.path());
    h.push("image", scene.outputs("image.0")[0]);
    h.run_frame();
    const auto found = h.outputs_as<Detections>("detections");
    ASSERT_EQ(found.size(), 1u);
    ASSERT_EQ(found[0]->items.size(), 1u);
    EXPECT_EQ(found[0]->items[0].label_name, "plate");
    EXPECT_EQ(found[0]->camera, "head_left");
    const auto truth = plate_box(*scene.outputs_as<Detections>("boxes.0")[0]);
    ASSERT_TRUE(truth);
    const cv::Point2d error = centre(found[0]->items[0].box) - centre(*truth);
    worst = std::max(worst, std::hypot(error.x, error.y));
    EXPECT_LT(std::hypot(error.x, error.y), 6.0) << "found " << found[0]->items[0].box << ", truth " << *truth;
  }
  std::cout << "[ figures  ] shape match at the table: largest box-centre error " << worst << " px\n";
  write_text(dir / "parked.yaml", parked_scene("{position: [2.1, 2.15, 0], yaw_deg: -15}"));
  auto scene = make_stage("stage: sim.scene\nparams: {scene: parked.yaml}\n", dir.path());
  ASSERT_TRUE(scene.run_frame());
  auto h = make_stage(kShape + "}\n", dir.path());
  h.push("image", scene.outputs("image.0")[0]);
  h.run_frame();
  const auto truth = plate_box(*scene.outputs_as<Detections>("boxes.0")[0]);
  ASSERT_TRUE(truth);
  for (const auto& d : h.outputs_as<Detections>("detections")[0]->items)
    EXPECT_LT((d.box & *truth).area(), 0.5 * truth->area()) << "15 deg off: not on the plate";
}

// Over the shipped approach (50 frames, up to 3 matches each): the plate is found in every frame at
// the table (40-49, in the template's scale range 0.8-1.2); off it, shape alone matches the table's
// and legs' edges now and then (measured 4 false matches in 50 frames, bound 8), which is why the
// paper fuses it with the colour regions (detect.fuse_regions).
TEST(ShapeMatch, OverTheApproachFoundAtTheTable) {
  ScratchDir dir;
  auto scene = make_stage("stage: sim.scene\nparams: {scene: " + (fs::path(VISIONPIPE_SOURCE_DIR) / "share/scenes/service_robot.yaml").string() +
                              "}\n",
                          dir.path());
  auto h = make_stage(kShape + ", max_matches: 3}\n", dir.path());
  int frame = 0, at_table = 0, false_matches = 0;
  while (scene.run_frame()) {
    h.push("image", scene.outputs("image.0").back());
    h.run_frame();
    const auto found = h.outputs_as<Detections>("detections").back();
    const auto truth = plate_box(*scene.outputs_as<Detections>("boxes.0").back());
    for (const auto& d : found->items) {
      const bool on_plate = truth && (d.box & *truth).area() > 0.5 * truth->area();
      if (!on_plate) ++false_matches;
      else if (frame >= 40) ++at_table;
    }
    ++frame;
  }
  EXPECT_EQ(frame, 50);
  std::cout << "[ figures  ] shape match over the approach: " << at_table << " of 10 at the table, " << false_matches
            << " false matches in 50 frames\n";
  EXPECT_LE(false_matches, 8);
  EXPECT_EQ(at_table, 10);
  h.close();
  EXPECT_GT(h.metrics().values.at("template_edge_points_count"), 100);
}

TEST(ShapeMatch, BadParametersAndTemplatesAreRefused) {
  ScratchDir dir;
  for (const auto& [params_text, key] : {std::pair{", min_angle_deg: 20, max_angle_deg: 10", "min_angle_deg"},
                                    {", min_scale: 1.5, max_scale: 1.2", "min_scale"}, {", canny_low: 400", "canny_low"},
                                    {", search_scale: 2", "search_scale"}, {", max_matches: 0", "max_matches"}}) {
    const std::string yaml = kShape + params_text + "}\n";  // clang 14: a lambda may not capture a structured binding
    const std::string message = error_of([&] { make_stage(yaml, dir.path()); });
    EXPECT_NE(message.find(key), std::string::npos) << message;
  }
  auto nowhere = make_stage("stage: detect.shape_match\nparams: {template: nowhere.png}\n", dir.path());
  nowhere.push("image", visionpipe::Image{cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), "c"});
  const std::string missing = error_of([&] { nowhere.run_frame(); });
  EXPECT_NE(missing.find("nowhere.png"), std::string::npos) << missing;
  // A flat template has no edges to vote with: refused at open, naming the file.
  cv::imwrite((dir / "flat.png").string(), cv::Mat(40, 60, CV_8UC1, cv::Scalar(128)));
  auto flat = make_stage("stage: detect.shape_match\nparams: {template: flat.png}\n", dir.path());
  flat.push("image", visionpipe::Image{cv::Mat(480, 640, CV_8UC1, cv::Scalar(0)), "c"});
  const std::string edges = error_of([&] { flat.run_frame(); });
  EXPECT_NE(edges.find("flat.png"), std::string::npos) << edges;
  EXPECT_NE(edges.find("0 edge points"), std::string::npos) << edges;
  // A float image is refused at the frame.
  auto h = make_stage(kShape + "}\n", dir.path());
  h.push("image", visionpipe::Image{cv::Mat(480, 640, CV_32FC1, cv::Scalar(0)), "c"});
  const std::string type = error_of([&] { h.run_frame(); });
  EXPECT_NE(type.find("8-bit"), std::string::npos) << type;
}

// eval.top_view through the one-stage harness: a known path comes out where it should be in the PNG
// (x right, y up, equal scale), truth and estimates in their colours, only the ids asked for; no
// point, no file; points of another frame, ids missing, and bad parameters are refused.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include "../../stage_test_support.hpp"

namespace {

using namespace vp_test;
using visionpipe::Points3D;

Points3D at(double x, double y, int id, const std::string& frame = "world") { return Points3D{{{x, y, 1.5}}, {id}, frame}; }

// Pixels of the picture that are clearly red-dominant (the first id's colour) or blue (the second's).
int count_colour(const cv::Mat& image, int channel) {
  int n = 0;
  for (int r = 0; r < image.rows; ++r)
    for (int c = 0; c < image.cols; ++c) {
      const cv::Vec3b p = image.at<cv::Vec3b>(r, c);
      const int other = channel == 2 ? std::max(p[0], p[1]) : std::max(p[1], p[2]);
      if (p[channel] > 150 && other < 90) ++n;
    }
  return n;
}

}  // namespace

TEST(TopView, DrawsThePathFromAboveWithEqualScale) {
  ScratchDir dir;
  auto h = make_stage("stage: eval.top_view\nparams: {path: path.png, size_px: 400, margin_m: 0, ids: [2, 5]}\n", dir.path());
  // Id 2 walks along x from 0 to 2 m at y = 0, then up to y = 1; id 7 is not drawn.
  for (int k = 0; k <= 30; ++k) {
    const double x = k <= 20 ? 0.1 * k : 2.0, y = k <= 20 ? 0.0 : 0.1 * (k - 20);
    Points3D estimate = at(x, y, 2);
    estimate.points.push_back({50, 50, 0});  // far away: would stretch the picture if drawn
    estimate.ids.push_back(7);
    h.push("estimate", estimate);
    h.push("truth", at(x, y, 2));
    h.run_frame();
  }
  h.close();
  EXPECT_EQ(h.metrics().values.at("estimates_count"), 31);
  EXPECT_EQ(h.metrics().values.at("truths_count"), 31);
  EXPECT_EQ(h.metrics().values.at("written_count"), 1);
  const cv::Mat image = cv::imread((dir / "path.png").string());
  ASSERT_FALSE(image.empty());
  // Extent 2 m x 1 m inside a 40 px border, 400 px for the longer side: 160 px per metre.
  EXPECT_EQ(image.cols, 400);
  EXPECT_EQ(image.rows, 160 + 80);
  const auto red_at = [&](int col, int row) {
    const cv::Vec3b p = image.at<cv::Vec3b>(row, col);
    return p[2] > 150 && p[0] < 120 && p[1] < 120;
  };
  EXPECT_TRUE(red_at(40, image.rows - 40)) << "(0, 0) at the bottom left";
  EXPECT_TRUE(red_at(40 + 320, image.rows - 40)) << "(2, 0) at the bottom right";
  EXPECT_TRUE(red_at(40 + 320, 40)) << "(2, 1) at the top right: y up";
  EXPECT_FALSE(red_at(40 + 160, 40 + 40)) << "nothing where no point was";
  EXPECT_GT(count_colour(image, 2), 100);
}

TEST(TopView, NoPointNoFileAndRefusals) {
  ScratchDir dir;
  auto empty = make_stage("stage: eval.top_view\nparams: {path: none.png, ids: [3]}\n", dir.path());
  empty.push("estimate", at(1, 1, 2));
  empty.run_frame();
  empty.close();
  EXPECT_EQ(empty.metrics().values.at("written_count"), 0);
  EXPECT_FALSE(fs::exists(dir / "none.png")) << "no picture of data that was not there";

  auto frames = make_stage("stage: eval.top_view\n", dir.path());
  frames.push("estimate", at(1, 1, 2));
  frames.run_frame();
  frames.push("estimate", at(1, 1, 2, "body"));
  const std::string other = error_of([&] { frames.run_frame(); });
  EXPECT_NE(other.find("'body'"), std::string::npos) << other;

  auto ids = make_stage("stage: eval.top_view\n", dir.path());
  ids.push("estimate", Points3D{{{0, 0, 0}}, {}, "world"});
  EXPECT_NE(error_of([&] { ids.run_frame(); }).find("ids"), std::string::npos);

  EXPECT_NE(error_of([&] { make_stage("stage: eval.top_view\nparams: {size_px: 10}\n", dir.path()); }).find("size_px"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: eval.top_view\nparams: {path: ''}\n", dir.path()); }).find("path"),
            std::string::npos);
  EXPECT_NE(error_of([&] { make_stage("stage: eval.top_view\nparams: {margin_m: -1}\n", dir.path()); }).find("margin_m"),
            std::string::npos);
}

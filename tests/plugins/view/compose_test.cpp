// The view's composition on its own: known images land on known pixels of the tile grid, labels and
// the status bar around them, overlays where their packets say.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "compose.hpp"

namespace {

using visionpipe::Detection;
using visionpipe::Detections;
using visionpipe::Image;
using visionpipe::Points3D;
using visionpipe::Roi;
using visionpipe::view::ComposeOptions;
using visionpipe::view::ViewComposer;
using visionpipe::view::ViewFrame;

// Pixels of `region` of `view` that differ from `colour`.
int pixels_unlike(const cv::Mat& view, const cv::Rect& region, const cv::Vec3b& colour) {
  int count = 0;
  for (int y = region.y; y < region.y + region.height; ++y)
    for (int x = region.x; x < region.x + region.width; ++x)
      if (view.at<cv::Vec3b>(y, x) != colour) ++count;
  return count;
}

// Pixels of `region` brighter than `level` in every channel (anti-aliased text on a dark strip).
int bright_pixels(const cv::Mat& view, const cv::Rect& region, int level) {
  int count = 0;
  for (int y = region.y; y < region.y + region.height; ++y)
    for (int x = region.x; x < region.x + region.width; ++x) {
      const cv::Vec3b p = view.at<cv::Vec3b>(y, x);
      if (p[0] > level && p[1] > level && p[2] > level) ++count;
    }
  return count;
}

Image solid(int width, int height, const cv::Vec3b& colour, const std::string& camera) {
  return Image{cv::Mat(height, width, CV_8UC3, cv::Scalar(colour[0], colour[1], colour[2])), camera};
}

TEST(ViewComposer, TilesImagesInAGridUnderTheirLabelsWithAStatusBar) {
  const cv::Vec3b red(0, 0, 255), green(0, 255, 0), blue(255, 0, 0);
  const Image a = solid(64, 48, red, "left"), b = solid(64, 48, green, "right"), c = solid(64, 48, blue, "");
  ViewComposer composer(ComposeOptions{});
  ViewFrame frame;
  frame.images = {&a, &b, &c};
  frame.frame_index = 7;
  frame.timestamp_ns = 1'500'000'000;
  const cv::Mat& view = composer.compose(frame);

  // Three tiles: a 2 x 2 grid (ceil(sqrt(3))), each under its label strip, a status bar below.
  const int row = 48 + ViewComposer::kLabelHeight;
  ASSERT_EQ(view.type(), CV_8UC3);
  EXPECT_EQ(view.cols, 2 * 64);
  EXPECT_EQ(view.rows, 2 * row + ViewComposer::kStatusHeight);
  EXPECT_EQ(composer.tile_rect(0), cv::Rect(0, ViewComposer::kLabelHeight, 64, 48));
  EXPECT_EQ(composer.tile_rect(1), cv::Rect(64, ViewComposer::kLabelHeight, 64, 48));
  EXPECT_EQ(composer.tile_rect(2), cv::Rect(0, row + ViewComposer::kLabelHeight, 64, 48));
  // Every pixel of each tile is its image's (nothing drawn over them without overlays).
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(0), red), 0);
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(1), green), 0);
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(2), blue), 0);
  // The fourth cell has no image: black.
  EXPECT_EQ(pixels_unlike(view, cv::Rect(64, row + ViewComposer::kLabelHeight, 64, 48), cv::Vec3b(0, 0, 0)), 0);
  // The label strips and the status bar hold text (white pixels on the dark strip).
  EXPECT_GT(bright_pixels(view, cv::Rect(0, 0, 64, ViewComposer::kLabelHeight), 150), 10) << "no label";
  const cv::Rect status(0, view.rows - ViewComposer::kStatusHeight, view.cols, ViewComposer::kStatusHeight);
  EXPECT_GT(bright_pixels(view, status, 150), 40) << "no frame index / time stamp text";
}

TEST(ViewComposer, ColumnsAndTileWidthScaleTheTiles) {
  const cv::Vec3b grey(90, 90, 90);
  const Image a = solid(80, 40, grey, "a"), b = solid(160, 80, grey, "b");
  ComposeOptions options;
  options.columns = 1;
  options.tile_width = 40;
  ViewComposer composer(options);
  ViewFrame frame;
  frame.images = {&a, &b};
  const cv::Mat& view = composer.compose(frame);
  EXPECT_EQ(view.cols, 40);
  EXPECT_EQ(view.rows, 2 * (20 + ViewComposer::kLabelHeight) + ViewComposer::kStatusHeight);
  EXPECT_DOUBLE_EQ(composer.tile_scale(0), 0.5);
  EXPECT_DOUBLE_EQ(composer.tile_scale(1), 0.25);
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(0), grey), 0);
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(1), grey), 0);
}

TEST(ViewComposer, GreyAndFloatImagesAreShownAsBgr) {
  const Image grey{cv::Mat(10, 10, CV_8UC1, cv::Scalar(77)), "g"};
  cv::Mat depth(10, 10, CV_32FC1, cv::Scalar(2.0f));
  depth(cv::Rect(0, 0, 5, 10)).setTo(4.0f);  // stretched: 4 m white, 2 m black
  const Image d{depth, "d"};
  ComposeOptions options;
  options.columns = 2;
  ViewComposer composer(options);
  ViewFrame frame;
  frame.images = {&grey, &d};
  const cv::Mat& view = composer.compose(frame);
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(0), cv::Vec3b(77, 77, 77)), 0);
  const cv::Rect tile = composer.tile_rect(1);
  EXPECT_EQ(pixels_unlike(view, cv::Rect(tile.x, tile.y, 5, 10), cv::Vec3b(255, 255, 255)), 0);
  EXPECT_EQ(pixels_unlike(view, cv::Rect(tile.x + 5, tile.y, 5, 10), cv::Vec3b(0, 0, 0)), 0);
}

TEST(ViewComposer, DetectionBoxIsDrawnWhereTheDetectionSaysOnItsCamerasTile) {
  const cv::Vec3b black(0, 0, 0);
  const Image left = solid(100, 80, black, "left"), right = solid(100, 80, black, "right");
  Detections boxes;
  boxes.camera = "right";  // the second tile, although it is the first overlay
  boxes.items.push_back(Detection{cv::Rect2d(30, 40, 20, 16), 0.9, 0, "target"});
  ViewComposer composer(ComposeOptions{});
  ViewFrame frame;
  frame.images = {&left, &right};
  frame.detections = {&boxes};
  const cv::Mat& view = composer.compose(frame);
  const cv::Rect tile = composer.tile_rect(1);
  const cv::Vec3b box_colour(0, 255, 0);  // label 0
  // The box's outline (2 px) on its first and last pixels, in the right tile; its inside untouched.
  for (const cv::Point p : {cv::Point(30, 40), cv::Point(49, 40), cv::Point(30, 55), cv::Point(49, 55), cv::Point(40, 40),
                            cv::Point(30, 48)})
    EXPECT_EQ(view.at<cv::Vec3b>(tile.tl() + p), box_colour) << p;
  EXPECT_EQ(pixels_unlike(view, cv::Rect(tile.x + 33, tile.y + 43, 14, 10), black), 0);
  // Nothing on the left tile.
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(0), black), 0);
}

TEST(ViewComposer, RoiAndProjectedPositionsAreDrawnAtTheirPixels) {
  const cv::Vec3b black(0, 0, 0);
  const Image image = solid(120, 90, black, "cam");
  Roi roi{cv::Rect(10, 10, 30, 20), "cam"};
  Points3D positions;
  positions.frame = "cam";
  positions.points = {{0.5, -0.25, 2.0}, {0.0, 0.0, -1.0}};  // the second behind the camera
  positions.ids = {4, 5};
  ComposeOptions options;
  options.positions_intrinsics = {100, 100, 60, 45};  // (0.5, -0.25, 2) -> (85, 32.5)
  ViewComposer composer(options);
  ViewFrame frame;
  frame.images = {&image};
  frame.rois = {&roi};
  frame.positions = {&positions};
  const cv::Mat& view = composer.compose(frame);
  const cv::Rect tile = composer.tile_rect(0);
  EXPECT_EQ(view.at<cv::Vec3b>(tile.tl() + cv::Point(10, 10)), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(view.at<cv::Vec3b>(tile.tl() + cv::Point(39, 29)), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(pixels_unlike(view, cv::Rect(tile.x + 12, tile.y + 12, 26, 16), black), 0) << "inside the ROI";
  const cv::Point cross = tile.tl() + cv::Point(85, 33);
  EXPECT_EQ(view.at<cv::Vec3b>(cross), cv::Vec3b(0, 255, 255));
  EXPECT_EQ(view.at<cv::Vec3b>(cross + cv::Point(5, 0)), cv::Vec3b(0, 255, 255));
  // The point behind the camera is nowhere: the tile's centre column below the ROI is black.
  EXPECT_EQ(pixels_unlike(view, cv::Rect(tile.x + 55, tile.y + 40, 10, 10), black), 0);
}

TEST(ViewComposer, PositionsWithoutIntrinsicsAreListed) {
  const cv::Vec3b black(0, 0, 0);
  const Image image = solid(200, 100, black, "cam");
  Points3D positions;
  positions.frame = "cam";
  positions.points = {{1, 2, 3}};
  ViewComposer composer(ComposeOptions{});
  ViewFrame frame;
  frame.images = {&image};
  frame.positions = {&positions};
  const cv::Mat& view = composer.compose(frame);
  const cv::Rect tile = composer.tile_rect(0);
  EXPECT_GT(pixels_unlike(view, cv::Rect(tile.x, tile.y + tile.height - 20, tile.width, 20), black), 30);
  EXPECT_EQ(pixels_unlike(view, cv::Rect(tile.x, tile.y, tile.width, 60), black), 0);
}

TEST(ViewComposer, AMissingImageLeavesItsTileBlackAndNoImageAtAllIsAnError) {
  ViewComposer composer(ComposeOptions{});
  EXPECT_THROW(composer.compose(ViewFrame{}), visionpipe::Error);
  const Image empty{};
  ViewFrame frame;
  frame.images = {&empty, nullptr};
  EXPECT_THROW(composer.compose(frame), visionpipe::Error);
  const cv::Vec3b red(0, 0, 255);
  const Image second = solid(30, 20, red, "b");
  frame.images = {nullptr, &second};
  const cv::Mat& view = composer.compose(frame);
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(0), cv::Vec3b(0, 0, 0)), 0);
  EXPECT_EQ(pixels_unlike(view, composer.tile_rect(1), red), 0);
}

TEST(ViewComposer, TheStatusBarChangesWithTheFrameIndex) {
  const Image image = solid(200, 50, cv::Vec3b(9, 9, 9), "cam");
  ViewComposer composer(ComposeOptions{});
  ViewFrame frame;
  frame.images = {&image};
  frame.frame_index = 7;
  const cv::Mat seven = composer.compose(frame).clone();
  frame.frame_index = 8;
  const cv::Mat& eight = composer.compose(frame);
  const cv::Rect status(0, eight.rows - ViewComposer::kStatusHeight, eight.cols, ViewComposer::kStatusHeight);
  EXPECT_GT(cv::norm(seven(status), eight(status), cv::NORM_L1), 0);
  const cv::Rect tiles(0, 0, eight.cols, eight.rows - ViewComposer::kStatusHeight);
  EXPECT_EQ(cv::norm(seven(tiles), eight(tiles), cv::NORM_L1), 0);
}

}  // namespace

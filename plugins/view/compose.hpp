// The view both view sinks show (view.window, view.web): N images tiled in a grid, each under a
// label strip, with the overlays the pipeline has for them, and a status bar with the frame index,
// the time stamp and the playback state.
//
// Layout. Tiles are `columns` wide (0: the smallest square grid, ceil(sqrt(N))); every tile has the
// size of the first image present scaled to `tile_width` (0: its own size, no scaling). An
// image of another size is scaled to the tile (aspect kept, top-left aligned, the rest black). Above
// each tile a kLabelHeight strip names it (its label, else the image's camera, else "image k"); the
// status bar (kStatusHeight) runs along the bottom. Grey and 16-bit / float images are shown as
// 8-bit BGR (float and 16-bit stretched from their minimum to their maximum).
//
// Overlays. Each overlay packet goes on the tile whose image names the same camera (Detections::
// camera, Roi::camera, Points3D::frame); when none does, on the tile of its own index in its array
// (the last tile past the end). Detections: a box per item in a colour per label, "name score"
// above it. ROIs: a thin white rectangle. Positions: with `positions_intrinsics` [fx, fy, cx, cy]
// each point in front of the camera is projected and drawn as a cross with its id; without them
// the first kMaxPositionLines points are listed as text at the tile's bottom left.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <visionpipe/geometry_types.hpp>
#include <visionpipe/types.hpp>

namespace visionpipe::view {

struct ComposeOptions {
  std::vector<std::string> labels;             // per tile; empty entries fall back to the camera
  int columns = 0;                             // 0 = ceil(sqrt(N))
  int tile_width = 0;                          // px; 0 = the first image's width
  std::vector<double> positions_intrinsics;    // empty, or fx, fy, cx, cy (px)
};

// What one call shows. Null entries are absent packets (an unconnected or silent overlay).
struct ViewFrame {
  std::vector<const Image*> images;
  std::vector<const Detections*> detections;
  std::vector<const Roi*> rois;
  std::vector<const Points3D*> positions;
  std::uint64_t frame_index = 0;
  std::int64_t timestamp_ns = 0;
  std::string state;  // "playing", "paused", ...: shown in the status bar
};

class ViewComposer {
 public:
  static constexpr int kLabelHeight = 20;
  static constexpr int kStatusHeight = 22;
  static constexpr int kMaxPositionLines = 8;

  explicit ViewComposer(ComposeOptions options) : options_(std::move(options)) {}

  // The composed BGR image (CV_8UC3), reused between calls: valid until the next compose().
  const cv::Mat& compose(const ViewFrame& frame);

  // Where tile k's image lies in the composed view of the last compose().
  cv::Rect tile_rect(size_t k) const;
  // The scale from image pixels to view pixels of tile k in the last compose().
  double tile_scale(size_t k) const { return scales_.at(k); }

 private:
  size_t tile_of(const std::string& camera, size_t index, const ViewFrame& frame) const;
  void draw_tile(size_t k, const Image& image);
  void draw_detections(const Detections& detections, size_t k);
  void draw_roi(const Roi& roi, size_t k);
  void draw_positions(const Points3D& positions, size_t k);

  ComposeOptions options_;
  cv::Mat canvas_;
  cv::Mat scratch_;  // an image converted to 8-bit BGR
  cv::Size tile_size_;
  int columns_ = 1;
  std::vector<double> scales_;
};

}  // namespace visionpipe::view

// visionpipe/common: whether a detection box is cut by the image border. Its edges are then the
// image's, not the object's, so anything computed from them (the ray through a sphere's centre,
// the box centre) is wrong; depth.at_detections and geometry.triangulate_disparity give such a box
// no point.
#pragma once

#include <opencv2/core.hpp>

namespace visionpipe::common {

// Boxes in the SDK's pixel coordinates (pixel k spans [k - 0.5, k + 0.5], so the image covers
// [-0.5, size - 0.5]): true when the box comes within margin_px of the border (margin 1: it holds
// a pixel of the first or last row or column; margin 0: only past the border). A negative margin
// takes every box as whole (the stages' border_margin_px -1, for a detector whose window has a
// margin around the object).
inline bool box_cut_by_border(const cv::Rect2d& box, const cv::Size& image, double margin_px) {
  if (margin_px < 0) return false;
  const double inner = margin_px - 0.5;
  return box.x < inner || box.y < inner || box.x + box.width > image.width - 1 - inner ||
         box.y + box.height > image.height - 1 - inner;
}

}  // namespace visionpipe::common

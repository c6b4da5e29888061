// The OpenCV interpolation flag for a stage's `interpolation` parameter (nearest, linear, cubic,
// area, lanczos4; anything else is linear: the stages' choices() have refused it already).
// Used by image.resize, image.undistort and stereo.rectify.
#pragma once

#include <string>

#include <opencv2/imgproc.hpp>

namespace visionpipe::common {

inline int interpolation_flag(const std::string& name) {
  if (name == "nearest") return cv::INTER_NEAREST;
  if (name == "cubic") return cv::INTER_CUBIC;
  if (name == "area") return cv::INTER_AREA;
  if (name == "lanczos4") return cv::INTER_LANCZOS4;
  return cv::INTER_LINEAR;
}

}  // namespace visionpipe::common

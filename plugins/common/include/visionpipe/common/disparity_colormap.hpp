// The colour-mapped PNG rendering of a disparity map: io.disparity_writer's pictures and
// eval.disparity's ground-truth picture use this one mapping, so the two compare pixel for pixel.
// Disparities map linearly from [min_disparity, min_disparity + num_disparities] of the map (or
// [0, max_disparity] when max_disparity > 0) through an OpenCV colour map; invalid pixels are black.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::common {

// The colour map names a `colormap` parameter accepts (for ParamBuilder::choices).
std::vector<std::string> disparity_colormap_names();
// 8-bit BGR rendering of a CV_32FC1 map; `colormap` is one of disparity_colormap_names().
cv::Mat colorize_disparity(const Disparity& disparity, double max_disparity, const std::string& colormap);

}  // namespace visionpipe::common

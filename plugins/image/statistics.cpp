#include "statistics.hpp"

namespace visionpipe::image {

void Statistics::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kIn);
  if (image.mat.empty()) VP_THROW("frame " << ctx.frame_index() << ": cannot measure an empty image");
  // Pool the channels: view the image as one channel of all samples (no copy for continuous Mats).
  const cv::Mat samples = image.mat.isContinuous() ? image.mat.reshape(1, 1) : image.mat.clone().reshape(1, 1);
  cv::Scalar mean, stddev;
  cv::meanStdDev(samples, mean, stddev);
  double min_value = 0, max_value = 0;
  cv::minMaxLoc(samples, &min_value, &max_value);
  Metrics out;
  out.values = {{"mean_intensity_dn", mean[0]},
                {"stddev_intensity_dn", stddev[0]},
                {"min_intensity_dn", min_value},
                {"max_intensity_dn", max_value}};
  ctx.put(kOut, std::move(out));
}

}  // namespace visionpipe::image

#include "visionpipe/common/disparity_colormap.hpp"

#include <opencv2/imgproc.hpp>

namespace visionpipe::common {
namespace {

int colormap_flag(const std::string& name) {
  if (name == "jet") return cv::COLORMAP_JET;
  if (name == "inferno") return cv::COLORMAP_INFERNO;
  if (name == "magma") return cv::COLORMAP_MAGMA;
  if (name == "plasma") return cv::COLORMAP_PLASMA;
  if (name == "viridis") return cv::COLORMAP_VIRIDIS;
  if (name == "bone") return cv::COLORMAP_BONE;
  if (name == "gray") return -1;
  return cv::COLORMAP_TURBO;
}

}  // namespace

std::vector<std::string> disparity_colormap_names() {
  return {"turbo", "jet", "inferno", "magma", "plasma", "viridis", "bone", "gray"};
}

cv::Mat colorize_disparity(const Disparity& disparity, double max_disparity, const std::string& colormap) {
  const double low = max_disparity > 0 ? 0.0 : disparity.min_disparity;
  const double high = max_disparity > 0 ? max_disparity : disparity.min_disparity + disparity.num_disparities;
  const double span = high > low ? high - low : 1.0;
  cv::Mat gray(disparity.values.size(), CV_8UC1);
  cv::Mat invalid(disparity.values.size(), CV_8UC1);
  for (int y = 0; y < gray.rows; ++y) {
    const float* d = disparity.values.ptr<float>(y);
    unsigned char* g = gray.ptr<unsigned char>(y);
    unsigned char* bad = invalid.ptr<unsigned char>(y);
    for (int x = 0; x < gray.cols; ++x) {
      bad[x] = Disparity::is_valid(d[x]) ? 0 : 255;
      g[x] = bad[x] ? 0 : cv::saturate_cast<unsigned char>((d[x] - low) * 255.0 / span);
    }
  }
  cv::Mat bgr;
  const int flag = colormap_flag(colormap);
  if (flag < 0)
    cv::cvtColor(gray, bgr, cv::COLOR_GRAY2BGR);
  else
    cv::applyColorMap(gray, bgr, flag);
  bgr.setTo(cv::Scalar::all(0), invalid);
  return bgr;
}

}  // namespace visionpipe::common

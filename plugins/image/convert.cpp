#include "convert.hpp"

#include <opencv2/imgproc.hpp>

namespace visionpipe::image {

void Convert::process(ProcessContext& ctx) {
  const Packet* in = ctx.input(kIn.name);
  const Image& image = ctx.require(kIn);
  const int channels = image.mat.channels();
  if (channels != 1 && channels != 3 && channels != 4)
    VP_THROW("frame " << ctx.frame_index() << ": cannot convert an image with " << channels
                      << " channels (expected 1, 3 or 4)");
  if ((to_gray_ && channels == 1) || (!to_gray_ && channels == 3)) {
    ctx.emit(kOut.name, *in);  // already in the requested layout: share, do not copy
    return;
  }
  Image out;
  out.camera = image.camera;
  int code = 0;
  if (to_gray_) code = channels == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY;
  else code = channels == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR;
  try {
    cv::cvtColor(image.mat, out.mat, code);
  } catch (const cv::Exception& e) {
    VP_THROW("frame " << ctx.frame_index() << ": cannot convert the image: " << e.err);
  }
  ctx.put(kOut, std::move(out));
}

}  // namespace visionpipe::image

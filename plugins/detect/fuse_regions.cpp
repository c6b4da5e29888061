#include "fuse_regions.hpp"

#include <cmath>

namespace visionpipe::detect {

namespace {
cv::Point2d centre(const cv::Rect2d& box) { return {box.x + box.width / 2, box.y + box.height / 2}; }
}  // namespace

void FuseRegions::Params::declare(ParamBinder<Params>& b) {
  b.field("epsilon_px", &Params::epsilon_px, "largest distance between an A and a B centre that agree (the paper's epsilon)")
      .unit("px").range(0, 1e6);
}

Detections FuseRegions::fuse(const Detections& a, const Detections& b, double epsilon_px) {
  Detections out;
  out.camera = a.camera;
  out.image_size = a.image_size;
  for (const Detection& region : a.items) {
    const cv::Point2d c = centre(region.box);
    for (const Detection& confirm : b.items) {
      const cv::Point2d d = centre(confirm.box) - c;
      if (std::hypot(d.x, d.y) < epsilon_px) {
        out.items.push_back(region);
        break;
      }
    }
  }
  return out;
}

void FuseRegions::process(ProcessContext& ctx) {
  const Detections& a = ctx.require(kA);
  const Detections& b = ctx.require(kB);
  if (!a.camera.empty() && !b.camera.empty() && a.camera != b.camera)
    VP_THROW("frame " << ctx.frame_index() << ": regions A are of camera '" << a.camera << "', regions B of camera '"
                      << b.camera << "': their centres cannot be compared");
  if (!a.image_size.empty() && !b.image_size.empty() && a.image_size != b.image_size)
    VP_THROW("frame " << ctx.frame_index() << ": regions A are in a " << a.image_size.width << "x" << a.image_size.height
                      << " image, regions B in a " << b.image_size.width << "x" << b.image_size.height
                      << " one: their centres cannot be compared");
  Detections kept = fuse(a, b, params_.epsilon_px);
  ++frames_;
  kept_ += kept.items.size();
  dropped_ += a.items.size() - kept.items.size();
  if (!kept.items.empty()) ++frames_with_region_;
  ctx.put(kDetections, std::move(kept));
}

Metrics FuseRegions::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["kept_count"] = static_cast<double>(kept_);
  m.values["dropped_count"] = static_cast<double>(dropped_);
  m.values["frames_with_region_count"] = static_cast<double>(frames_with_region_);
  return m;
}

}  // namespace visionpipe::detect

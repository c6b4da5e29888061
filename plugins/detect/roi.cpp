#include "roi.hpp"

#include <cmath>

namespace visionpipe::detect {

void RoiStage::Params::declare(ParamBinder<Params>& b) {
  b.field("mode", &Params::mode, "fixed: the rectangle `rect`; detection: around the best detection")
      .choices({"fixed", "detection"});
  b.field("rect", &Params::rect, "mode fixed: [x, y, width, height]").check(checks::list_size(4)).unit("px");
  b.field("margin", &Params::margin, "mode detection: growth of the box on each side").range(0.0, 1e5);
  b.field("margin_unit", &Params::margin_unit, "px, or pct of the box's width (left/right) and height (top/bottom)")
      .choices({"px", "pct"});
  b.field("size_px", &Params::size_px, "mode detection: fixed [width, height] centred on the detection; [0, 0] = margin")
      .check(checks::list_size(2)).min(0).unit("px");
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.mode == "fixed" && p.rect.size() == 4 && (p.rect[2] <= 0 || p.rect[3] <= 0))
      issues.push_back({"rect", "mode fixed needs a positive width and height, got [" + std::to_string(p.rect[0]) +
                                    ", " + std::to_string(p.rect[1]) + ", " + std::to_string(p.rect[2]) + ", " +
                                    std::to_string(p.rect[3]) + "]"});
    if (p.size_px.size() == 2) {
      const bool sized = p.size_px[0] > 0 || p.size_px[1] > 0;
      if (sized && (p.size_px[0] <= 0 || p.size_px[1] <= 0))
        issues.push_back({"size_px", "needs both width and height positive, or [0, 0] for the margin"});
      if (sized && p.margin > 0)
        issues.push_back({"margin", "set either size_px or margin, not both (margin " + format_value(p.margin) +
                                        " with size_px set); set margin: 0"});
    }
  });
}

cv::Rect RoiStage::around(const cv::Rect2d& box) const {
  const double cx = box.x + box.width / 2.0, cy = box.y + box.height / 2.0;
  double half_w, half_h;
  if (params_.size_px[0] > 0) {
    half_w = params_.size_px[0] / 2.0;
    half_h = params_.size_px[1] / 2.0;
  } else {
    const double mx = params_.margin_unit == "pct" ? params_.margin / 100.0 * box.width : params_.margin;
    const double my = params_.margin_unit == "pct" ? params_.margin / 100.0 * box.height : params_.margin;
    half_w = box.width / 2.0 + mx;
    half_h = box.height / 2.0 + my;
  }
  // Whole pixels whose centres lie inside [c - half, c + half] (pixel k covers [k - 0.5, k + 0.5]);
  // a fixed size is kept exactly.
  const int x0 = static_cast<int>(std::ceil(cx - half_w));
  const int y0 = static_cast<int>(std::ceil(cy - half_h));
  if (params_.size_px[0] > 0) return {x0, y0, params_.size_px[0], params_.size_px[1]};
  const int x1 = static_cast<int>(std::floor(cx + half_w));
  const int y1 = static_cast<int>(std::floor(cy + half_h));
  return {x0, y0, std::max(0, x1 - x0 + 1), std::max(0, y1 - y0 + 1)};
}

void RoiStage::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kImage);
  const cv::Rect full(0, 0, image.mat.cols, image.mat.rows);
  ++frames_;
  Roi out;
  out.camera = image.camera;
  if (params_.mode == "fixed") {
    out.rect = cv::Rect(params_.rect[0], params_.rect[1], params_.rect[2], params_.rect[3]) & full;
  } else {
    const auto detections = ctx.get(kDetections);
    if (!detections)
      VP_THROW("frame " << ctx.frame_index() << ": mode 'detection' needs a detections packet, but input "
                        << "'detections' has none (connect it, or use mode: fixed)");
    if (!detections->camera.empty() && !image.camera.empty() && detections->camera != image.camera)
      VP_THROW("frame " << ctx.frame_index() << ": the detections are from camera '" << detections->camera
                        << "' but the image is from camera '" << image.camera << "'");
    if (detections->image_size.area() > 0 && detections->image_size != full.size())
      VP_THROW("frame " << ctx.frame_index() << ": the detections are for a " << detections->image_size.width << "x"
                        << detections->image_size.height << " region but the image is " << full.width << "x"
                        << full.height << "; detect.roi needs full-image detections (coordinates: image)");
    const Detection* best = nullptr;
    for (const Detection& d : detections->items)
      if (!best || d.score > best->score) best = &d;
    if (best) out.rect = around(best->box) & full;
  }
  if (out.rect.empty()) {
    out.rect = cv::Rect();
    ++empty_;
  }
  ctx.put(kRoi, std::move(out));
}

Metrics RoiStage::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)}, {"empty_count", static_cast<double>(empty_)}}};
}

}  // namespace visionpipe::detect

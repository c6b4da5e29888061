#include "rectify_detections.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include <visionpipe/common/box_border.hpp>
#include <visionpipe/common/undistort_points.hpp>

namespace visionpipe::stereo {

void RectifyDetections::Params::declare(ParamBinder<Params>& b) {
  b.field("view", &Params::view, "the camera the boxes were found in: the pair's left or right").choices({"left", "right"});
  b.field("outline", &Params::outline,
          "what of a box is moved: the box itself (holds any object inside it), or the ellipse inscribed in "
          "it (a round object's silhouette: a tighter box)")
      .choices({"box", "ellipse"});
  b.field("edge_samples", &Params::edge_samples,
          "points sampled along each edge of a box, corners included (an ellipse: 4 times as many around it)")
      .range(2, 1000);
  b.field("border_margin_px", &Params::border_margin_px,
          "a box this close to the original image's border was cut by it and is dropped; -1 = keep every box")
      .range(-1, 1000)
      .unit("px");
}

Contract RectifyDetections::contract() {
  return Contract{}
      .input(kDetections)
      .input(kGeometry)
      .output(kRectified)
      .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
      .metric("boxes_count", "count", MetricGoal::kNone, "boxes moved into the rectified image")
      .metric("dropped_count", "count", MetricGoal::kNone, "boxes falling outside the rectified image, dropped")
      .metric("cut_count", "count", MetricGoal::kNone,
              "boxes within border_margin_px of the original image's border (cut by it), dropped");
}

void RectifyDetections::process(ProcessContext& ctx) {
  const Detections& in = ctx.require(kDetections);
  const StereoGeometry& g = ctx.require(kGeometry);
  ++frames_;
  const bool left = params_.view == "left";
  const cv::Matx33d& K = left ? g.K1 : g.K2;
  const std::vector<double>& D = left ? g.D1 : g.D2;
  const cv::Matx33d& R = left ? g.R1 : g.R2;
  const cv::Matx34d& P = left ? g.P1 : g.P2;
  if (K(0, 0) <= 0 || K(2, 2) != 1.0 || g.image_size.area() == 0)
    VP_THROW("frame " << ctx.frame_index() << ": the stereo geometry has no original calibration of the " << params_.view
                      << " camera (K fx " << K(0, 0) << ", rectified size " << g.image_size
                      << "); connect stereo.rectify's geometry");
  if (!g.calibration_image_size.empty() && !in.image_size.empty() && in.image_size != g.calibration_image_size)
    VP_THROW("frame " << ctx.frame_index() << ": the detections were made on a " << in.image_size.width << "x"
                      << in.image_size.height << " image, the calibration is for " << g.calibration_image_size.width
                      << "x" << g.calibration_image_size.height);

  Detections out;
  out.camera = in.camera;
  out.image_size = g.image_size;
  const int n = params_.edge_samples;
  const bool ellipse = params_.outline == "ellipse";
  std::vector<cv::Point2d> outline, moved;
  const cv::Rect2d image(-0.5, -0.5, g.image_size.width, g.image_size.height);
  const cv::Size original = in.image_size.empty() ? g.calibration_image_size : in.image_size;
  for (const Detection& d : in.items) {
    if (!original.empty() && common::box_cut_by_border(d.box, original, params_.border_margin_px)) {
      ++cut_;
      continue;
    }
    outline.clear();
    const cv::Rect2d& b = d.box;
    if (ellipse) {
      // The ellipse inscribed in the box: a round object's outline (4 n points around it).
      const cv::Point2d centre(b.x + b.width / 2, b.y + b.height / 2);
      for (int k = 0; k < 4 * n; ++k) {
        const double a = 2 * CV_PI * k / (4 * n);
        outline.emplace_back(centre.x + b.width / 2 * std::cos(a), centre.y + b.height / 2 * std::sin(a));
      }
    } else {
      for (int k = 0; k < n; ++k) {
        const double s = static_cast<double>(k) / (n - 1);
        outline.emplace_back(b.x + s * b.width, b.y);
        outline.emplace_back(b.x + s * b.width, b.y + b.height);
        outline.emplace_back(b.x, b.y + s * b.height);
        outline.emplace_back(b.x + b.width, b.y + s * b.height);
      }
    }
    moved.clear();
    for (const cv::Point2d& p : outline)
      if (const std::optional<cv::Point2d> q = common::undistort_point(p, K, D, R, P, g.lens)) moved.push_back(*q);
    if (moved.size() < outline.size()) {  // part of the box lies where the lens model does not reach
      ++dropped_;
      continue;
    }
    double x0 = moved[0].x, x1 = x0, y0 = moved[0].y, y1 = y0;
    for (const cv::Point2d& p : moved) {
      x0 = std::min(x0, p.x), x1 = std::max(x1, p.x);
      y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
    }
    const cv::Rect2d box = cv::Rect2d(x0, y0, x1 - x0, y1 - y0) & image;
    if (box.area() <= 0) {
      ++dropped_;
      continue;
    }
    ++boxes_;
    out.items.push_back({box, d.score, d.label, d.label_name});
  }
  ctx.put(kRectified, std::move(out));
}

Metrics RectifyDetections::metrics() const {
  Metrics m;
  m.values["frames_count"] = static_cast<double>(frames_);
  m.values["boxes_count"] = static_cast<double>(boxes_);
  m.values["dropped_count"] = static_cast<double>(dropped_);
  m.values["cut_count"] = static_cast<double>(cut_);
  return m;
}

}  // namespace visionpipe::stereo

#include "hough_circle.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace visionpipe::detect {

void HoughCircle::Params::declare(ParamBinder<Params>& b) {
  b.field("method", &Params::method, "Hough variant: gradient (HOUGH_GRADIENT) or gradient_alt (HOUGH_GRADIENT_ALT)")
      .choices({"gradient", "gradient_alt"});
  b.field("dp", &Params::dp, "inverse accumulator resolution: 1 = image resolution, 2 = half").range(1.0, 8.0);
  b.field("min_dist_px", &Params::min_dist_px, "minimum distance between detected centres").range(1e-3, 1e5).unit("px");
  b.field("canny_threshold", &Params::canny_threshold, "upper threshold of the internal Canny detector (param1)")
      .range(1e-3, 1000.0);
  b.field("accumulator_threshold", &Params::accumulator_threshold,
          "param2: gradient = votes a centre needs; gradient_alt = circle perfectness in (0, 1]")
      .range(1e-3, 1e5);
  b.field("min_radius_px", &Params::min_radius_px, "smallest radius searched, full-resolution pixels")
      .range(0, 1e5).unit("px");
  b.field("max_radius_px", &Params::max_radius_px, "largest radius searched, full-resolution pixels; 0 = no limit")
      .range(0, 1e5).unit("px");
  b.field("blur", &Params::blur, "smoothing before the transform").choices({"none", "gaussian", "median"});
  b.field("blur_kernel_px", &Params::blur_kernel_px, "smoothing kernel size").range(3, 31).check(checks::odd()).unit("px");
  b.field("downscale", &Params::downscale, "search on the image shrunk by this factor (coarse, fast); 1 = full size")
      .range(1.0, 16.0);
  b.field("max_circles", &Params::max_circles, "strongest circles kept").range(1, 1000);
  b.field("refine", &Params::refine, "edge_fit: sub-pixel centre and radius from a robust fit to edge points")
      .choices({"none", "edge_fit"});
  b.field("refine_band_px", &Params::refine_band_px, "edge search half-width around the Hough radius")
      .range(1.0, 100.0).unit("px");
  b.field("refine_rays", &Params::refine_rays, "rays of the edge search").range(16, 3600);
  b.field("refine_min_edge", &Params::refine_min_edge, "weakest edge accepted by the refinement (|dI/dr|)")
      .range(0.0, 1e4).unit("grey levels/px");
  b.field("refine_sigma_px", &Params::refine_sigma_px, "Gaussian smoothing of the refinement patch; 0 = none")
      .range(0.0, 10.0).unit("px");
  b.field("coordinates", &Params::coordinates,
          "image: full-image pixels (ROI offset added back); roi: ROI-local pixels (the pixel-offset method)")
      .choices({"image", "roi"});
  b.cross_check([](const Params& p, std::vector<ParamIssue>& issues) {
    if (p.max_radius_px > 0 && p.max_radius_px < p.min_radius_px)
      issues.push_back({"max_radius_px", "must be 0 (no limit) or at least min_radius_px (" +
                                             std::to_string(p.min_radius_px) + "), got " +
                                             std::to_string(p.max_radius_px)});
    if (p.method == "gradient_alt" && p.accumulator_threshold > 1.0)
      issues.push_back({"accumulator_threshold", "with method gradient_alt it is a perfectness in (0, 1], got " +
                                                     format_value(p.accumulator_threshold)});
    if (p.method == "gradient" && p.accumulator_threshold < 1.0)
      issues.push_back({"accumulator_threshold", "with method gradient it is a vote count, at least 1, got " +
                                                     format_value(p.accumulator_threshold)});
  });
}

Detections HoughCircle::detect(const cv::Mat& gray) {
  Detections out;
  out.image_size = gray.size();
  // Shrink first, then smooth: the coarse search then costs a fraction of a full-size filter.
  const cv::Mat* search = &gray;
  double scale = 1.0;
  if (params_.downscale > 1.0) {
    const cv::Size small_size(std::max(1, static_cast<int>(std::lround(gray.cols / params_.downscale))),
                              std::max(1, static_cast<int>(std::lround(gray.rows / params_.downscale))));
    cv::resize(gray, small_, small_size, 0, 0, cv::INTER_AREA);
    search = &small_;
    scale = static_cast<double>(gray.cols) / small_size.width;
  }
  if (params_.blur == "gaussian") {
    cv::GaussianBlur(*search, smoothed_, cv::Size(params_.blur_kernel_px, params_.blur_kernel_px), 0);
    search = &smoothed_;
  } else if (params_.blur == "median") {
    cv::medianBlur(*search, smoothed_, params_.blur_kernel_px);
    search = &smoothed_;
  }

  const int min_radius = static_cast<int>(std::floor(params_.min_radius_px / scale));
  const int max_radius = params_.max_radius_px > 0
                             ? std::max(min_radius, static_cast<int>(std::ceil(params_.max_radius_px / scale)))
                             : 0;
  std::vector<cv::Vec4f> circles;
  try {
    cv::HoughCircles(*search, circles, params_.method == "gradient_alt" ? cv::HOUGH_GRADIENT_ALT : cv::HOUGH_GRADIENT,
                     params_.dp, params_.min_dist_px / scale, params_.canny_threshold,
                     params_.accumulator_threshold, min_radius, max_radius);
  } catch (const cv::Exception& e) {
    VP_THROW("cv::HoughCircles failed on a " << search->cols << "x" << search->rows << " image: " << e.err);
  }
  // OpenCV returns them strongest first; keep that order explicitly.
  std::stable_sort(circles.begin(), circles.end(), [](const cv::Vec4f& a, const cv::Vec4f& b) { return a[3] > b[3]; });
  if (circles.size() > static_cast<size_t>(params_.max_circles)) circles.resize(static_cast<size_t>(params_.max_circles));

  RefineOptions refine;
  refine.band_px = params_.refine_band_px;
  refine.rays = params_.refine_rays;
  refine.min_edge_strength = params_.refine_min_edge;
  refine.smoothing_sigma_px = params_.refine_sigma_px;
  for (const cv::Vec4f& c : circles) {
    // Pixel k of the small image covers full-resolution [(k - 0.5)·s, (k + 0.5)·s] - 0.5.
    Circle circle{{(c[0] + 0.5) * scale - 0.5, (c[1] + 0.5) * scale - 0.5}, c[2] * scale};
    if (params_.refine == "edge_fit") {
      // A refined circle far from the Hough one locked onto another edge: keep the Hough circle.
      if (auto r = refine_circle(gray, circle, refine);
          r && cv::norm(r->circle.center - circle.center) <= params_.refine_band_px &&
          std::abs(r->circle.radius - circle.radius) <= params_.refine_band_px) {
        circle = r->circle;
        ++refined_;
      }
    }
    Detection d;
    d.box = cv::Rect2d(circle.center.x - circle.radius, circle.center.y - circle.radius, 2 * circle.radius,
                       2 * circle.radius);
    d.score = c[3];
    d.label = 0;
    d.label_name = "circle";
    out.items.push_back(std::move(d));
  }
  return out;
}

void HoughCircle::process(ProcessContext& ctx) {
  const Image& image = ctx.require(kImage);
  const auto roi = ctx.get(kRoi);
  ++frames_;
  if (image.mat.empty() || image.mat.depth() != CV_8U ||
      (image.mat.channels() != 1 && image.mat.channels() != 3 && image.mat.channels() != 4))
    VP_THROW("frame " << ctx.frame_index() << ": Hough circle detection needs a non-empty 8-bit grey, BGR or BGRA "
                      << "image, got " << image.mat.cols << "x" << image.mat.rows << " "
                      << cv::typeToString(image.mat.type()));
  if (roi && !roi->camera.empty() && !image.camera.empty() && roi->camera != image.camera)
    VP_THROW("frame " << ctx.frame_index() << ": the ROI is for camera '" << roi->camera
                      << "' but the image is from camera '" << image.camera << "'");
  const cv::Rect full(0, 0, image.mat.cols, image.mat.rows);
  const cv::Rect region = roi ? (roi->rect & full) : full;
  const bool roi_coordinates = params_.coordinates == "roi";

  Detections detections;
  if (!region.empty()) {
    const cv::Mat view = image.mat(region);  // no copy
    if (view.channels() == 1) gray_ = view;
    else cv::cvtColor(view, gray_, view.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
    detections = detect(gray_);
    if (!roi_coordinates) {
      for (Detection& d : detections.items) {
        d.box.x += region.x;
        d.box.y += region.y;
      }
    }
  }
  detections.image_size = roi_coordinates ? region.size() : full.size();
  detections.camera = image.camera;
  if (!detections.items.empty()) ++frames_with_circle_;
  circles_ += detections.items.size();
  ctx.put(kDetections, std::move(detections));
}

Metrics HoughCircle::metrics() const {
  return {{{"frames_count", static_cast<double>(frames_)},
           {"frames_with_circle_count", static_cast<double>(frames_with_circle_)},
           {"circles_count", static_cast<double>(circles_)},
           {"refined_count", static_cast<double>(refined_)}}};
}

}  // namespace visionpipe::detect

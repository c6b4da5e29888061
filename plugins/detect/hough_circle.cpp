#include "hough_circle.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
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
  b.field("channel", &Params::channel,
          "what the transform sees: gray, or one channel of a BGR image (saturation: HSV S, for a coloured target)")
      .choices({"gray", "saturation", "red", "green", "blue"});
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

namespace {

// The single channel the transform runs on (see the `channel` parameter).
void to_channel(const cv::Mat& image, const std::string& channel, cv::Mat& out) {
  if (image.channels() == 1) {
    out = image;
    return;
  }
  if (channel == "gray") {
    cv::cvtColor(image, out, image.channels() == 3 ? cv::COLOR_BGR2GRAY : cv::COLOR_BGRA2GRAY);
  } else if (channel == "saturation") {
    cv::Mat bgr = image, hsv;
    if (image.channels() == 4) cv::cvtColor(image, bgr, cv::COLOR_BGRA2BGR);
    cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);  // 8-bit: S in 0..255
    cv::extractChannel(hsv, out, 1);
  } else {
    cv::extractChannel(image, out, channel == "blue" ? 0 : channel == "green" ? 1 : 2);
  }
}

}  // namespace

Detections HoughCircle::detect(const cv::Mat& image) {
  VP_CHECK(!image.empty() && image.depth() == CV_8U, "Hough circle detection needs a non-empty 8-bit image");
  VP_CHECK(image.channels() != 1 || params_.channel == "gray",
           "channel '" << params_.channel << "' needs a colour (BGR) image, got a single-channel one");
  Detections out;
  out.image_size = image.size();
  // Shrink first, then convert and smooth: the coarse search then costs a fraction of the full size.
  double scale = 1.0;
  bool have_full_channel = false;
  if (params_.downscale > 1.0) {
    const cv::Size small_size(std::max(1, static_cast<int>(std::lround(image.cols / params_.downscale))),
                              std::max(1, static_cast<int>(std::lround(image.rows / params_.downscale))));
    cv::resize(image, small_, small_size, 0, 0, cv::INTER_AREA);
    to_channel(small_, params_.channel, search_);
    scale = static_cast<double>(image.cols) / small_size.width;
  } else {
    to_channel(image, params_.channel, full_channel_);
    search_ = full_channel_;
    have_full_channel = true;
  }
  const cv::Mat* search = &search_;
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
  const cv::Rect whole(0, 0, image.cols, image.rows);
  for (const cv::Vec4f& c : circles) {
    // OpenCV reports the centre of the winning accumulator cell; pixel k of the small image
    // covers full-resolution [(k - 0.5)·s, (k + 0.5)·s] - 0.5.
    Circle circle{{(c[0] + 0.5) * scale - 0.5, (c[1] + 0.5) * scale - 0.5}, c[2] * scale};
    if (params_.refine == "edge_fit") {
      // At full resolution: the whole converted image, or just a patch around the circle of a
      // shrunk search (converting all of a large image would cost more than the search).
      cv::Rect patch = whole;
      const cv::Mat* source = &full_channel_;
      if (!have_full_channel) {
        const double reach = circle.radius + params_.refine_band_px + 4.0;
        patch = cv::Rect(static_cast<int>(std::floor(circle.center.x - reach)),
                         static_cast<int>(std::floor(circle.center.y - reach)),
                         static_cast<int>(std::ceil(2 * reach)) + 1, static_cast<int>(std::ceil(2 * reach)) + 1) &
                whole;
        to_channel(image(patch), params_.channel, patch_channel_);
        source = &patch_channel_;
      }
      const cv::Point2d offset(patch.x, patch.y);
      const Circle local{circle.center - offset, circle.radius};
      // A refined circle far from the Hough one locked onto another edge: keep the Hough circle.
      if (auto r = patch.empty() ? std::nullopt : refine_circle(*source, local, refine);
          r && cv::norm(r->circle.center - local.center) <= params_.refine_band_px &&
          std::abs(r->circle.radius - local.radius) <= params_.refine_band_px) {
        circle = {r->circle.center + offset, r->circle.radius};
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
  if (image.mat.channels() == 1 && params_.channel != "gray")
    VP_THROW("frame " << ctx.frame_index() << ": channel '" << params_.channel
                      << "' needs a colour (BGR) image, but camera '" << image.camera << "' gives a grey one");
  if (roi && !roi->camera.empty() && !image.camera.empty() && roi->camera != image.camera)
    VP_THROW("frame " << ctx.frame_index() << ": the ROI is for camera '" << roi->camera
                      << "' but the image is from camera '" << image.camera << "'");
  const cv::Rect full(0, 0, image.mat.cols, image.mat.rows);
  const cv::Rect region = roi ? (roi->rect & full) : full;
  const bool roi_coordinates = params_.coordinates == "roi";

  Detections detections;
  if (!region.empty()) {
    detections = detect(image.mat(region));  // a view: no copy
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

// detect.hough_circle — circles by the Hough transform (cv::HoughCircles), optionally inside an
// ROI, with an optional sub-pixel refinement of each centre.
//
// Purpose: find circular targets (the static-target paper's ball) on a whole image or inside an
//          ROI. The searched region is optionally shrunk (`downscale`, for a fast coarse search on
//          large images), reduced to one channel (`channel`), optionally smoothed, and given to
//          cv::HoughCircles; circles are kept strongest first. With refine: edge_fit, each circle
//          is moved onto the image's edge at full resolution, on the unsmoothed channel image
//          (radial edge profiles + robust circle fit, circle_fit.hpp) — the Hough centre is
//          quantised to dp-wide accumulator cells, the refined one is not. A refined circle more
//          than refine_band_px from the Hough one is discarded (it locked onto another edge).
// Output:  one box per circle, centre ± radius, strongest first; score = the votes
//          cv::HoughCircles reports, label 0 "circle"; image_size = the searched region's size with
//          coordinates: roi, else the image's. The roi input is clipped to the image; an empty one
//          gives no detections.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe detect.hough_circle`.
// Errors:  validate: max_radius_px < min_radius_px, an accumulator threshold outside the method's
//          range; process: a non-8-bit or empty image, a colour channel asked of a grey image, an
//          ROI for another camera.
//
//   - id: circle_left
//     stage: detect.hough_circle
//     params: {min_radius_px: 80, max_radius_px: 120, accumulator_threshold: 40, coordinates: roi}
//     inputs: {image: rectify.left, roi: roi_left.roi}
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include "circle_fit.hpp"

namespace visionpipe::detect {

class HoughCircle final : public Stage {
 public:
  static constexpr std::string_view kName = "detect.hough_circle";
  static constexpr std::string_view kSummary =
      "Hough circle detection on an image or inside an ROI, with sub-pixel edge refinement";
  static constexpr InputPort<Image> kImage{"image", "8-bit grey or BGR image"};
  static constexpr InputPort<Roi> kRoi{"roi", "search only inside this rectangle", false};
  static constexpr OutputPort<Detections> kDetections{"detections", "circles as boxes, strongest first"};

  struct Params {
    std::string method = "gradient";
    double dp = 1.0;
    double min_dist_px = 20.0;
    double canny_threshold = 100.0;
    double accumulator_threshold = 30.0;
    int min_radius_px = 0;
    int max_radius_px = 0;
    std::string channel = "gray";
    std::string blur = "median";
    int blur_kernel_px = 5;
    double downscale = 1.0;
    int max_circles = 10;
    std::string refine = "edge_fit";
    double refine_band_px = 4.0;
    int refine_rays = 180;
    double refine_min_edge = 4.0;
    double refine_sigma_px = 1.0;
    std::string coordinates = "image";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).input(kRoi).output(kDetections)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("frames_with_circle_count", "count", MetricGoal::kNone, "frames with at least one circle")
        .metric("circles_count", "count", MetricGoal::kNone, "circles found over all frames")
        .metric("refined_count", "count", MetricGoal::kNone, "circles whose centre and radius were refined");
  }
  explicit HoughCircle(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The detection itself, on an 8-bit grey or BGR(A) image (exposed for tests and the benchmark).
  // Circles in the image's pixels, strongest first.
  Detections detect(const cv::Mat& image);

 private:
  Params params_;
  // Scratch buffers reused across frames.
  cv::Mat small_, search_, smoothed_, full_channel_, patch_channel_;
  std::uint64_t frames_ = 0, frames_with_circle_ = 0, circles_ = 0, refined_ = 0;
};

}  // namespace visionpipe::detect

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
// Ports:   in  image       (image)       8-bit grey or BGR
//          in  roi         (stereo.roi)  optional: search only inside this rectangle (clipped to the
//                                        image); an empty rectangle gives no detections
//          out detections  (detections)  one box per circle, centre ± radius, strongest first;
//                                        score = the votes cv::HoughCircles reports for the circle,
//                                        label 0 "circle";
//                                        image_size = the searched region's size in roi coordinates,
//                                        else the image's
// Params:  method                 enum    gradient (HOUGH_GRADIENT) | gradient_alt       default gradient
//          dp                     double  [1, 8] inverse accumulator resolution          default 1
//          min_dist_px            double  [0.001, 1e5] minimum distance between centres  default 20
//          canny_threshold        double  [0.001, 1000] upper Canny threshold (param1; the lower is half
//                                         for gradient)                                   default 100
//          accumulator_threshold  double  gradient: votes needed, [1, 1e5] (param2); gradient_alt:
//                                         circle "perfectness" in (0, 1]                 default 30
//          min_radius_px          int     [0, 1e5] smallest radius, full-resolution px   default 0
//          max_radius_px          int     [0, 1e5] largest radius; 0 = no limit           default 0
//          channel                enum    gray | saturation (HSV S) | red | green | blue: what
//                                         the transform sees; a coloured target whose grey level
//                                         equals its background's stands out in saturation  default gray
//          blur                   enum    none | gaussian | median, before the transform  default median
//          blur_kernel_px         int     [3, 31] odd smoothing kernel size               default 5
//          downscale              double  [1, 16] search on the image shrunk by this factor
//                                         (INTER_AREA); results in full-resolution px     default 1
//          max_circles            int     [1, 1000] strongest circles kept                default 10
//          refine                 enum    none | edge_fit                                 default edge_fit
//          refine_band_px         double  [1, 100] edge search half-width around the radius  default 4
//          refine_rays            int     [16, 3600] rays of the edge search              default 180
//          refine_min_edge        double  [0, 1e4] weakest edge accepted, grey levels/px  default 4
//          refine_sigma_px        double  [0, 10] Gaussian smoothing of the refinement patch  default 1
//          coordinates            enum    image: full-image pixels (the ROI's offset added back) |
//                                         roi: ROI-local pixels, as the pixel-offset method
//                                         measures them (geometry.triangulate_pixel_offset adds
//                                         the offset)                                    default image
// Errors:  validate: max_radius_px < min_radius_px, an accumulator threshold outside the method's
//          range; process: a non-8-bit or empty image, a colour channel asked of a grey image, an
//          ROI for another camera.
// Metrics: frames_count, frames_with_circle_count, circles_count, refined_count.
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

  static Contract contract() { return Contract{}.input(kImage).input(kRoi).output(kDetections); }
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

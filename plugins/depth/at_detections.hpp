// depth.at_detections — the 3-D position of each colour-image detection, from a registered depth
// camera (the RGB-D + IMU cooperative localisation paper's Eqs. 6-11).
//
// Purpose: an RGB-D camera's depth sensor is a second camera beside the colour one, with its own
//          intrinsics M_D and pose: P_C = R P_D + T (Eq. 6), R and T taken here from the pipeline's
//          frame tree (the transform depth_camera -> color_camera; a rig's cameras declared as
//          static edges). Each valid depth pixel (u_D, v_D, Z_D) is back-projected through M_D
//          (Eq. 7), moved by R, T and projected into the colour image (Eqs. 8-10; Eq. 9's Z_C = Z_D r33 +
//          t3 is this move's z on the depth camera's axis), the nearest surface winning where several land on one colour pixel:
//          the aligned depth image, colour camera's size, z in the colour camera's frame (0 = none).
//          The paper finds the depth pixel of a colour pixel through the fundamental matrix
//          (Eq. 11), which needs the depth itself to pick the point on the epipolar line; warping the
//          depth image forward gives the same correspondence without that search.
//          For each detection, a robust statistic of the aligned depths in the central
//          window_fraction of its box (median or mean; `statistic` so `visionpipe compare` can swap
//          them): holes (0) and edge pixels (a valid 3x3 neighbour differing by more than
//          edge_threshold_m: mixed foreground/background depths) are left out. The point lies on the
//          box's viewing ray: its direction bisects the angles of the box's left/right and
//          top/bottom edges, which for a sphere is exactly the ray through its centre (the box
//          centre pixel is not: off-axis, a sphere's image is an ellipse centred away from its
//          centre's projection). P = Z (x, y, 1) with (x, y) that ray's normalised coordinates;
//          then surface_offset_m is added along the ray, from the visible surface to the object's
//          reference point (a sphere's radius gives its centre: the paper's [D/2 0 0]).
//          A box within border_margin_px of the image border is cut by it: its edges are not the
//          object's, so neither is the ray; it gets no point (counted: truncated_count). A robot
//          half out of view was 0.1-0.2 m off (three-robots.yaml, robots entering and leaving).
//          A detector whose window has a margin around the object may reach past the image without
//          cutting it: -1 uses every box (two-robots-hog.yaml).
// Covariance (colour camera frame): along the ray, the statistic's standard error (sample spread
//          / sqrt(n), times sqrt(pi/2) for the median; the spread 1.4826 MAD for the median), in
//          range, but at least range_sigma_min_m: over thousands of pixels the standard error
//          falls to hundredths of a millimetre while the biases it cannot see (the box's whole-pixel
//          edges, the surface's curvature in the window, the depth correction's residual) stay near
//          1 mm (two-robots.yaml: mean per-axis errors 0.7-1.0 mm), so the default is 1 mm; across
//          it, pixel_sigma_px at the point's range over the colour focal length.
// Ports:   detections (detections, exact): boxes in the colour image; depth (image, exact): the
//          depth camera's image, CV_32FC1 metres, 0 = hole. Outputs: points (points3d, frame =
//          color_camera, ids = detection labels; a detection with fewer than min_valid_pixels
//          valid depths gives no point and is counted), aligned_depth (image, the colour camera's
//          size and name).
// Robots:  several robots carrying the same RGB-D rig keep their frames apart by a prefix
//          (sim.scene's frame_prefix, the frames block's `prefix`): color_camera and depth_camera
//          are then the frame names (r2/rgb1) and frame_prefix (r2/) is taken off them to find the
//          cameras in the `cameras` file.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe depth.at_detections`.
// Errors:  validate: color_camera or depth_camera not a frame of the pipeline's frame tree, or no
//          chain joining them (file:line:col). open: a camera missing from the `cameras` file (it
//          lists those it has), a file without image sizes, a dynamic edge between the two cameras.
//          process (names the frame): a depth image that is not CV_32FC1 or not the depth camera's
//          size, detections whose image size is not the colour camera's.
//
//   frames:
//     - {child: rgb1, parent: body, translation: [0.19, 0, 0], rpy_deg: [-90, 0, -90]}
//     - {child: depth1, parent: body, translation: [0.19, -0.025, 0], rpy_deg: [-90, 0, -90]}
//   nodes:
//     - id: locate
//       stage: depth.at_detections
//       params: {cameras: ../../share/scenes/cooperative_two_robots.yaml, color_camera: rgb1,
//                depth_camera: depth1, statistic: median, surface_offset_m: 0.175}
//       inputs: {detections: scene.boxes.0, depth: correct.depth}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/visionpipe.hpp>
#include <visionpipe/geometry_types.hpp>

namespace visionpipe::depth {

class AtDetections final : public Stage {
 public:
  static constexpr std::string_view kName = "depth.at_detections";
  static constexpr std::string_view kSummary =
      "3-D position of each colour detection from a registered depth camera (robust depth over the box)";
  static constexpr InputPort<Detections> kDetections{"detections", "boxes in the colour camera's image"};
  static constexpr InputPort<Image> kDepth{"depth", "the depth camera's image, CV_32FC1 metres, 0 = hole"};
  static constexpr OutputPort<Points3D> kPoints{"points", "one point per located detection, in color_camera's frame"};
  static constexpr OutputPort<Image> kAligned{"aligned_depth", "depth registered to the colour camera (z, m, 0 = none)"};

  struct Params {
    std::string cameras;
    std::string color_camera;
    std::string depth_camera;
    std::string frame_prefix;
    std::string statistic = "median";
    double window_fraction = 0.5;
    double edge_threshold_m = 0.02;
    double surface_offset_m = 0.0;
    int min_valid_pixels = 10;
    double pixel_sigma_px = 0.5;
    double border_margin_px = 1;
    double range_sigma_min_m = 0.001;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDetections).input(kDepth).output(kPoints).output(kAligned)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("detections_count", "count", MetricGoal::kNone, "detections read")
        .metric("located_count", "count", MetricGoal::kNone, "detections given a point")
        .metric("no_depth_count", "count", MetricGoal::kLower, "detections with fewer than min_valid_pixels valid depths")
        .metric("truncated_count", "count", MetricGoal::kNone, "detections cut by the image border, given no point")
        .metric("mean_valid_pixels", "count", MetricGoal::kNone, "valid depths per located detection, mean")
        .metric("edge_excluded_pct", "pct", MetricGoal::kNone, "window pixels with a depth left out as edges")
        .metric("aligned_coverage_pct", "pct", MetricGoal::kNone, "colour pixels given a depth, mean over frames");
  }
  explicit AtDetections(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  void align(const cv::Mat& depth, cv::Mat& aligned);
  cv::Point2d normalised(const cv::Point2d& pixel) const;  // colour pixel -> undistorted (x/z, y/z)

  Params params_;
  cv::Matx33d K_color_, R_;  // R, T: depth camera -> colour camera (Eq. 6)
  cv::Vec3d T_;
  cv::Mat D_color_;
  bool color_distorted_ = false;
  LensModel color_lens_ = LensModel::kPinhole;
  cv::Size color_size_, depth_size_;
  std::vector<cv::Point2f> depth_rays_;  // undistorted normalised (x, y) of every depth pixel, row-major
  std::vector<float> window_;            // scratch: one window's depths
  std::vector<cv::Point3d> moved_;       // scratch: a frame's depth points in the colour camera
  std::vector<cv::Point2d> projected_;   // scratch: their colour pixels
  std::uint64_t frames_ = 0, detections_ = 0, located_ = 0, no_depth_ = 0, truncated_ = 0;
  double valid_sum_ = 0, window_depths_ = 0, edge_excluded_ = 0, coverage_sum_ = 0;
};

}  // namespace visionpipe::depth

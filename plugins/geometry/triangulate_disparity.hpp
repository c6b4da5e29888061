// geometry.triangulate_disparity — target positions from a rectified disparity map (the
// traditional and ROI-matching localisation methods of the static-target paper, eq. 14).
//
// Purpose: for each target region (a detection box on the LEFT rectified image), take a robust
//          statistic of the valid disparities inside the region and triangulate the region's
//          centre: X = B·x/d, Y = B·y/d, Z = B·f/d (x, y relative to the left principal point), or
//          the same through Q. The point is in the left rectified camera frame (geometry.frame),
//          metres. Note that a disparity map sees the target's SURFACE: for a ball of radius r and
//          a region of relative size s, the median visible surface lies r·sqrt(1 - s²/2) in front
//          of the centre (0.82·r for s = 0.8), which the paper's method does not correct; with
//          sphere_radius_m this stage does (below). A box within border_margin_px of the image
//          border is cut by it (its centre and edges are not the target's): no point, counted
//          (truncated_count; 0.12-0.13 m off on the panoramic rig's image edges). The point is then on the ray that bisects the
//          angles of the box's opposite edges (through a sphere's centre at any angle off the
//          axis, where the box centre's ray is not), moved from the surface to the centre along it.
// Output:  ids first_id + k for the k-th detection by decreasing score; each point's covariance
//          from disparity_sigma_px and center_sigma_px through the triangulation's Jacobian (its
//          depth part grows with Z^2: s_Z = Z^2 s_d / (f B)); per-frame metrics packet:
//          targets_count, triangulated_count and, for the best target, disparity_px and
//          valid_fraction.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.triangulate_disparity`.
// Errors:  validate: sphere_radius_m with region box or statistic trimmed_mean;
//          process: disparity map and geometry image sizes differ; a detection box outside the
//          map is clipped (entirely outside: no point, counted as not triangulated).
//
//   - id: triangulate
//     stage: geometry.triangulate_disparity
//     params: {statistic: median, region_scale: 0.8}
//     inputs: {disparity: match.disparity, detections: locate.detections, geometry: rectify.geometry}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include "triangulation.hpp"

namespace visionpipe::geometry {

class TriangulateDisparity final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.triangulate_disparity";
  static constexpr std::string_view kSummary =
      "3-D target positions from a robust statistic of the disparities inside each target region";
  static constexpr InputPort<Disparity> kDisparity{"disparity", "left-view disparity of the rectified pair"};
  static constexpr InputPort<Detections> kDetections{"detections", "target regions in left rectified pixels"};
  static constexpr InputPort<StereoGeometry> kGeometry{"geometry", "geometry of the rectified pair"};
  static constexpr OutputPort<Points3D> kPoints{"points", "target positions, left rectified frame, metres"};
  static constexpr OutputPort<Metrics> kMetrics{"metrics", "per-frame counts and the best target's disparity"};

  struct Params {
    std::string statistic = "median";
    double trim_fraction = 0.1;
    std::string region = "ellipse";
    double region_scale = 0.8;
    double min_valid_fraction = 0.2;
    std::string method = "direct";
    int max_targets = 1;
    int first_id = 0;
    double sphere_radius_m = 0.0;
    double border_margin_px = 1;
    double disparity_sigma_px = 0.25;
    double center_sigma_px = 1.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDisparity).input(kDetections).input(kGeometry).output(kPoints).output(kMetrics)
        .metric("targets_count", "count", MetricGoal::kNone, "detections seen")
        .metric("triangulated_count", "count", MetricGoal::kNone, "detections given a 3-D position")
        .metric("truncated_count", "count", MetricGoal::kNone, "detections cut by the image border, given no point");
  }
  explicit TriangulateDisparity(const Params& params);
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // What one target region yields; exposed for tests.
  struct RegionResult {
    bool ok = false;
    double disparity = 0;       // the statistic, px
    double valid_fraction = 0;  // valid pixels / pixels of the region
    cv::Point2d center;         // region centre, left rectified pixels
  };
  RegionResult measure_region(const cv::Mat& disparity, const cv::Rect2d& box);

 private:
  Params params_;
  Statistic statistic_;
  double surface_to_center_m_ = 0;  // sphere_radius_m: depth from the surface statistic to the centre
  std::vector<float> scratch_;  // the region's valid disparities, reused across frames
  std::uint64_t targets_total_ = 0, triangulated_total_ = 0, truncated_total_ = 0;
};

}  // namespace visionpipe::geometry

// detect.shape_match — shape-based matching trained from a template image: the generalized Hough
// transform over rotation and scale (OpenCV's cv::GeneralizedHoughGuil).
//
// Purpose: the service-robot paper finds its plate twice, by colour and by shape (section 2.3, its
//          ref. [20]), and keeps the regions both agree on (detect.fuse_regions). The shape model is
//          trained once, in open(), from a template image (`template`, 8-bit, e.g. a crop of the
//          object rendered by the scene: share/templates/README.md says how each was made): its
//          Canny edges and their gradient directions (Guil, Gonzalez and Perez's method: pairs of
//          edge points whose gradients differ by a fixed angle, invariant to rotation and scale).
//          Each frame's edges vote for the template's rotation, scale and position; every peak
//          with at least the thresholds' votes is a match.
// Why Guil and not linemod (opencv_contrib rgbd): Guil searches rotation and scale itself from one
//          template, is in OpenCV's imgproc (no further library), and votes with contour edges as the
//          paper's shape matching does; linemod needs one template per rotation and scale, trained
//          from views of the object, and is built for many objects at once.
// Output:  detections: one per match, strongest first (at most max_matches): the axis-aligned box of
//          the template's rectangle turned and scaled about the match's centre (clipped to the
//          image), score = its position votes, label / label_name from the parameters. Each match's
//          angle (deg) and scale go to the log at debug level.
// Perspective: a view from another heading is not the template turned; the angles between its
//          edges change. angle_epsilon_deg is how far the gradient directions of a pair of edge
//          points may differ from the template's (Guil's angle epsilon, OpenCV's default 1): 4 finds
//          the service-robot plate from headings 8 deg off the template's, 6 finds 15 but matches
//          the table's edges elsewhere.
// Speed:   Guil's cost grows with the edge points squared, the angle and scale steps: the search
//          runs on the image scaled by search_scale (the template too), and the found positions are
//          scaled back; the accumulator's resolution is dp (2 = half the search image's pixels).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe detect.shape_match`.
// Errors:  validate: min_angle_deg above max_angle_deg, min_scale above max_scale, canny_low above
//          canny_high. open: the template cannot be read (names the file) or has too few edges.
//          process: an image that is not 8-bit grey or BGR.
//
//   - id: plate_shape
//     stage: detect.shape_match
//     params: {template: ../../share/templates/service_robot_plate.png, min_angle_deg: -30, max_angle_deg: 30,
//              label: 8, label_name: plate}
//     inputs: {image: scene.image.0}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::detect {

class ShapeMatch final : public Stage {
 public:
  static constexpr std::string_view kName = "detect.shape_match";
  static constexpr std::string_view kSummary =
      "shape-based matching trained from a template image: generalized Hough (Guil) over rotation and scale";
  static constexpr InputPort<Image> kImage{"image", "8-bit grey or BGR image"};
  static constexpr OutputPort<Detections> kDetections{"detections", "one box per match, strongest first"};

  struct Params {
    std::string template_file;
    double min_angle_deg = -30;
    double max_angle_deg = 30;
    double angle_step_deg = 1;
    double min_scale = 0.8;
    double max_scale = 1.2;
    double scale_step = 0.05;
    double angle_epsilon_deg = 4;
    double canny_low = 150;
    double canny_high = 300;
    int angle_votes = 100;
    int scale_votes = 50;
    int position_votes = 30;
    double search_scale = 1.0;
    double dp = 2;
    double min_distance_px = 20;
    int max_matches = 1;
    int label = 0;
    std::string label_name = "shape";
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).output(kDetections)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("frames_with_match_count", "count", MetricGoal::kNone, "frames with at least one match")
        .metric("matches_count", "count", MetricGoal::kNone, "matches reported over the run")
        .metric("template_edge_points_count", "count", MetricGoal::kNone, "edge points of the trained template");
  }
  explicit ShapeMatch(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  cv::Ptr<cv::GeneralizedHoughGuil> guil_;
  cv::Size template_size_;  // full resolution
  int template_edges_ = 0;
  cv::Mat grey_, search_;  // scratch, reused across frames
  std::vector<cv::Vec4f> positions_;
  std::vector<cv::Vec3i> votes_;
  std::uint64_t frames_ = 0, frames_with_match_ = 0, matches_ = 0;
};

}  // namespace visionpipe::detect

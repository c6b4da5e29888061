// geometry.object_angle — an object's angle about the vertical from the straight edges of its image
// region: the service-robot paper's object angle (section 2.3), generalised to a tilted camera.
//
// Purpose: the paper dilates the object's region ("expansion"), finds its edges with Canny, keeps
//          the edge lines longer than a threshold and averages their angle (a mean filter), then
//          adds the neck's rotation: phi_object = phi + theta. Here the region is the best detection
//          (label filter, highest score) grown by dilate_px; Canny edges in it, line segments by
//          the probabilistic Hough transform (cv::HoughLinesP), segments shorter than min_length_px
//          dropped, each kept one refitted to its edge pixels (least squares; Hough's end points
//          follow its quantised angle). Instead of adding a neck angle to an image angle (exact only for a camera
//          looking straight down), each segment's end points are back-projected (rays through the
//          pixels with the camera's intrinsics) onto the horizontal plane z = h of target_frame
//          through the object's 3-D point (the camera's pose at the frame's timestamp from the
//          frame tree: camera_frame -> target_frame, the head's pan/tilt a dynamic edge), and the
//          segment's direction is measured there, so the camera's tilt and pan are accounted for.
//          A horizontal edge keeps its direction whatever the plane's height (its back-projection
//          is scaled about the camera's foot point), so an error of the 3-D point costs nothing
//          in angle; the point only puts the plane on the right side of the camera.
// Mean angle: angles are taken modulo period_deg. 90 (the default): the two edge directions of a
//          rectangle fold onto one, so all four edges vote and the angle is defined mod 90 (a
//          plate, a tray, a book); 180: directions without that symmetry, the two families of a
//          rectangle stay apart and only the dominant one (the longer edges in total) counts.
//          The dominant family is the angle with the most plane length within
//          family_tolerance_deg; its segments are kept and averaged by a length-weighted
//          circular mean of the angles scaled onto the circle (2 pi a / period), so 44 and -44
//          deg (mod 90) average to 45, not 0.
// Output:  angle (scalar, deg): the object's edge direction about target_frame's z axis (x -> y),
//          in [-period/2, period/2); no packet when no segment was kept (counted), so an
//          evaluation counts the frame as missed.
// Ports:   image (image, exact): 8-bit grey or BGR image of the camera, undistorted (or rectified)
//          with the camera matrix of `calibration` kept. detections (detections, exact): the
//          object's region(s). points (points3d, exact): the object's 3-D point (point_id, else
//          the first) in the frame it names. transforms (transform array, latest, optional):
//          dynamic edges of the frame tree (as geometry.transform).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.object_angle`.
// Errors:  open: the calibration file or camera (names file, line, cameras). validate: camera_frame
//          or target_frame not in the frame tree, period_deg not 90 or 180, canny_low above
//          canny_high. process (names the frame): an image or detections of another size than the
//          camera's, an image that is not 8-bit, points naming no frame, point_id not among the
//          points, no chain of the tree to target_frame. A frame without a region or a point, a
//          plane behind the camera or no segment kept are not errors: no angle, counted.
//
//   - id: plate_angle
//     stage: geometry.object_angle
//     params: {calibration: ../../share/scenes/service_robot.yaml, camera: head_left, camera_frame: head_left,
//              target_frame: body, label: 8}
//     inputs: {image: scene.image.0, detections: plate.detections, points: scene.positions.0,
//              transforms: [head.transform]}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <visionpipe/frames.hpp>
#include <visionpipe/visionpipe.hpp>

#include "dynamic_transforms.hpp"

#include <visionpipe/common/camera_intrinsics.hpp>

#include "edge_angles.hpp"

namespace visionpipe::geometry {

class ObjectAngle final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.object_angle";
  static constexpr std::string_view kSummary =
      "an object's angle about the vertical from the Canny/Hough edge lines of its region, on the horizontal plane";
  static constexpr InputPort<Image> kImage{"image", "the camera's image (undistorted or rectified, camera matrix kept)"};
  static constexpr InputPort<Detections> kDetections{"detections", "the object's region(s) in that image"};
  static constexpr InputPort<Points3D> kPoints{"points", "the object's 3-D point (the plane's height), in the frame it names"};
  static constexpr const InputPort<RigidTransform>& kTransforms = kDynamicTransforms;
  static constexpr OutputPort<Scalar> kAngle{"angle", "the object's angle about target_frame's z (deg, mod period_deg)"};

  struct Params {
    std::string calibration;
    std::string camera;
    std::string camera_frame;
    std::string target_frame;
    int label = -1;
    int point_id = -1;
    int dilate_px = 6;
    double canny_low = 50;
    double canny_high = 150;
    double hough_theta_deg = 0.5;
    int hough_votes = 20;
    double max_gap_px = 3;
    double min_length_px = 25;
    double period_deg = 90;
    double family_tolerance_deg = 5;
    double plane_offset_m = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kImage).input(kDetections).input(kPoints).input(kTransforms).output(kAngle)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("measured_count", "count", MetricGoal::kNone, "frames with an angle")
        .metric("frames_without_region_count", "count", MetricGoal::kNone, "frames without a detection of the label or a point")
        .metric("lines_found_count", "count", MetricGoal::kNone, "Hough segments found in the regions, over the run")
        .metric("lines_kept_count", "count", MetricGoal::kNone,
                "segments long enough, on the plane and in the dominant family, over the run");
  }
  explicit ObjectAngle(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  common::CameraIntrinsics camera_;
  FrameTree tree_;
  cv::Mat grey_, edges_;  // scratch, reused across frames
  std::vector<cv::Vec4i> lines_;
  std::vector<cv::Point> edge_pixels_;
  std::uint64_t frames_ = 0, measured_ = 0, without_region_ = 0, lines_found_ = 0, lines_kept_ = 0;
};

}  // namespace visionpipe::geometry

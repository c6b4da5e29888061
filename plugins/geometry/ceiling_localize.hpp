// geometry.ceiling_localize — a mark seen by a fixed (ceiling) camera, put on the horizontal plane
// at its known height: the service-robot paper's global-vision localization (its Eqs. 1-5),
// generalised to a camera of any pose.
//
// Purpose: the paper's ceiling camera looks straight down from height H_C at a mark on the robot
//          at height H_R, so the mark's image offset scales to the floor by (H_C - H_R) / f. Here
//          the camera may be tilted: the mark's image point (the centre of its detection box) is
//          turned into a ray with the camera's intrinsics (read from `calibration`, as
//          image.undistort reads them: a rig, scene or stereo calibration file; with
//          pixels: distorted the lens distortion is removed with cv::undistortPoints, or
//          cv::fisheye::undistortPoints for a fisheye camera, with
//          undistorted, the default, the image went through image.undistort with its camera
//          matrix kept), the ray is moved into target_frame through the pipeline's frame tree
//          (camera_frame -> target_frame at the frame's timestamp: the camera's pose is data, in
//          the `frames:` block), and cut with the plane z = mark_height_m of target_frame (z up).
//          The paper's fixed scales and shifts (K_height, K_width, m, n) are what the frame tree's
//          transform and the intrinsics give.
// Output:  points (points3d, frame target_frame): one point per detection kept (label filter; a
//          box within border_margin_px of the image border is dropped: the mark is partly outside
//          the image and its box centre is not the mark's; at most max_marks, highest score first), id `id` (or id + k for the k-th); none when no
//          mark was seen (the packet is still sent, empty, so an evaluation counts the frame as
//          missed). The point is the mark's centre at mark_height_m; the robot's floor position is
//          its (x, y) when the mark sits above the robot's origin.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.ceiling_localize`.
// Errors:  open: the calibration file or camera (names file, line, cameras). validate:
//          camera_frame or target_frame not in the frame tree (file:line). process: detections of
//          another camera or image size than the calibration's (names the frame); a ray that
//          does not reach the plane (parallel to it, or the plane behind the camera) is not an
//          error: the detection is dropped and counted (rays_missing_plane_count).
//
//   frames:
//     - {child: ceiling, parent: world, translation: [2.5, 2.0, 2.75], rpy_deg: [180, 0, -90]}
//   nodes:
//     - id: locate
//       stage: geometry.ceiling_localize
//       params: {calibration: scene.yaml, camera: ceiling, camera_frame: ceiling, target_frame: world,
//                mark_height_m: 1.273, label: 2}
//       inputs: {detections: mark.detections}
#pragma once

#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

#include <visionpipe/frames.hpp>
#include <visionpipe/visionpipe.hpp>

#include <visionpipe/common/camera_intrinsics.hpp>

namespace visionpipe::geometry {

class CeilingLocalize final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.ceiling_localize";
  static constexpr std::string_view kSummary =
      "marks seen by a fixed camera cut with the horizontal plane at their height, in the room frame";
  static constexpr InputPort<Detections> kDetections{"detections", "the mark's detections in the camera's image"};
  static constexpr OutputPort<Points3D> kPoints{"points", "mark centres on the plane, in target_frame"};

  struct Params {
    std::string calibration;
    std::string camera;
    std::string camera_frame;
    std::string target_frame;
    double mark_height_m = 0.0;
    std::string pixels = "undistorted";
    int label = -1;
    int max_marks = 1;
    int id = 0;
    int border_margin_px = 1;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kDetections).output(kPoints)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("located_count", "count", MetricGoal::kNone, "marks put on the plane")
        .metric("frames_without_mark_count", "count", MetricGoal::kNone, "frames with no detection kept")
        .metric("cut_by_border_count", "count", MetricGoal::kNone,
                "detections dropped because their box reaches the image border (the mark is partly outside)")
        .metric("rays_missing_plane_count", "count", MetricGoal::kNone,
                "detections whose ray is parallel to the plane or meets it behind the camera");
  }
  explicit CeilingLocalize(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The point where the ray of pixel `pixel` (undistorted pixels of camera matrix K) meets the
  // plane z = height of the frame `camera_to_target` maps into; nullopt when it does not.
  static std::optional<cv::Point3d> on_plane(const cv::Point2d& pixel, const cv::Matx33d& K,
                                             const RigidTransform& camera_to_target, double height);

 private:
  Params params_;
  common::CameraIntrinsics camera_;
  FrameTree tree_;
  std::uint64_t frames_ = 0, located_ = 0, without_mark_ = 0, missing_plane_ = 0, cut_by_border_ = 0;
};

}  // namespace visionpipe::geometry

// geometry.triangulate_general — two-view triangulation for NON-rectified cameras, the closed form
// of the binocular measurement paper (eq. 11).
//
// Purpose: the target centre seen by two pinhole cameras related by p_right = R·p_left + T (the
//          paper's N and G; OpenCV's stereoCalibrate convention) is triangulated without
//          rectification:
//            Z = fa (fb·Gx - xb·Gz) / (xb (N31 xa + N32 ya + N33 fa) - fb (N11 xa + N12 ya + N13 fa)),
//            X = Z·xa / fa,  Y = Z·ya / fa,
//          with (xa, ya), (xb, yb) the image coordinates relative to each principal point, in pixels
//          of the focal lengths fa = K1(0,0), fb = K2(0,0). Pixels are first normalised through K
//          (so fx != fy and skew are handled) and, with `undistort`, freed of lens distortion D1/D2
//          (cv::fisheye::undistortPoints when the geometry's lens is a fisheye).
//          The point is in the LEFT camera's frame (geometry.left_camera), metres. The best-scoring
//          detection of each image is the target, its box centre the target centre.
//          Detections are in full-image pixels of the unrectified images; no point when either
//          image has no detection.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.triangulate_general`.
// Errors:  process: geometry without K1, K2 or T; a degenerate equation for the pair (e.g.
//          horizontal with a purely vertical baseline).
//
//   - id: triangulate
//     stage: geometry.triangulate_general
//     params: {equation: best}
//     inputs: {left: circle_left.detections, right: circle_right.detections, geometry: calib.geometry}
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

#include "triangulation.hpp"

namespace visionpipe::geometry {

class TriangulateGeneral final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.triangulate_general";
  static constexpr std::string_view kSummary =
      "closed-form two-view triangulation for non-rectified cameras from R, T and focal lengths";
  static constexpr InputPort<Detections> kLeft{"left", "target in the unrectified left image"};
  static constexpr InputPort<Detections> kRight{"right", "target in the unrectified right image"};
  static constexpr InputPort<StereoGeometry> kGeometry{"geometry", "calibration K, D, R, T"};
  static constexpr OutputPort<Points3D> kPoints{"points", "the target in the left camera frame, metres"};

  struct Params {
    std::string equation = "best";
    bool undistort = true;
    int first_id = 0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kLeft).input(kRight).input(kGeometry).output(kPoints)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("triangulated_count", "count", MetricGoal::kNone, "targets given a 3-D position");
  }
  explicit TriangulateGeneral(const Params& params);
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  GeneralEquation equation_;
  std::uint64_t frames_ = 0, triangulated_ = 0;
};

}  // namespace visionpipe::geometry

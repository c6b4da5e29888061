// calib.perturb — hands the pipeline a stereo calibration with a chosen error, while the images
// still come from the true cameras.
//
// Purpose: how much does a method's error grow when the calibration is off? Put this stage between
//          the calibration (geometry.stereo_calibration, or a stereo.geometry from anywhere) and
//          the stages that use it (stereo.rectify's `calibration` input, the triangulators), and
//          sweep its settings (`visionpipe sweep`). The errors, each 0 by default:
//            intrinsics   fx, fy scaled by 1 + focal_error_pct / 100; cx, cy moved by
//                         principal_error_px along principal_direction_deg (0 = +x, 90 = +y); k1
//                         changed by distortion_k1_error — of the camera(s) `cameras` names
//            rotation     R' = dR · R, dR a rotation of rotation_error_deg about rotation_axis
//                         (x, y, z of the right camera, or a random unit axis drawn from `seed`)
//            translation  T' = T + translation_error_mm · u, u = translation_axis (x, y, z or a
//                         random unit vector from `seed`)
//          The rectification of the output (P1, P2, Q, R1, R2) is recomputed from the perturbed
//          calibration (cv::stereoRectify for `alpha`, `zero_disparity`), so every consumer sees
//          one consistent, wrong calibration. The perturbation is drawn once per input calibration
//          (the same every frame) and depends only on the parameters and `seed`.
// Metrics: the error the output really has, measured against the input: rotation_error_deg (angle
//          of R'·Rᵀ), translation_error_mm (|T' - T|), baseline_error_mm (|T'| - |T|), focal and
//          principal-point errors per camera. What the stage claims is checked on what it emits.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe calib.perturb`.
// Errors:  process: a calibration OpenCV cannot rectify after the change (names the frame).
//
//   - id: wrong_calibration
//     stage: calib.perturb
//     params: {rotation_error_deg: 0.05, rotation_axis: y}
//     inputs: {geometry: calibration.geometry}
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include <visionpipe/geometry_types.hpp>
#include <visionpipe/visionpipe.hpp>

namespace visionpipe::calib {

class Perturb final : public Stage {
 public:
  static constexpr std::string_view kName = "calib.perturb";
  static constexpr std::string_view kSummary =
      "a stereo calibration with a chosen intrinsic, distortion, rotation or translation error";
  static constexpr InputPort<StereoGeometry> kIn{"geometry", "the true calibration of the pair"};
  static constexpr OutputPort<StereoGeometry> kOut{"geometry", "the calibration with the error, rectification recomputed"};

  struct Params {
    double focal_error_pct = 0.0;
    double principal_error_px = 0.0;
    double principal_direction_deg = 0.0;
    double distortion_k1_error = 0.0;
    std::string cameras = "both";
    double rotation_error_deg = 0.0;
    std::string rotation_axis = "random";
    double translation_error_mm = 0.0;
    std::string translation_axis = "random";
    int seed = 1;
    double alpha = 0.0;
    bool zero_disparity = true;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kIn).output(kOut)
        .metric("frames_count", "count", MetricGoal::kNone, "frames processed")
        .metric("rotation_error_deg", "deg", MetricGoal::kNone, "angle between the output's R and the input's")
        .metric("translation_error_mm", "mm", MetricGoal::kNone, "|T' - T|")
        .metric("baseline_error_mm", "mm", MetricGoal::kNone, "|T'| - |T|")
        .metric("focal_error_pct_left", "pct", MetricGoal::kNone, "left fx' / fx - 1")
        .metric("focal_error_pct_right", "pct", MetricGoal::kNone, "right fx' / fx - 1")
        .metric("principal_error_px_left", "px", MetricGoal::kNone, "left principal point moved by")
        .metric("principal_error_px_right", "px", MetricGoal::kNone, "right principal point moved by");
  }
  explicit Perturb(const Params& params) : params_(params) {}
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

  // The perturbed calibration of `truth` (exposed for tests).
  std::shared_ptr<StereoGeometry> perturb(const StereoGeometry& truth) const;

 private:
  Params params_;
  const void* last_input_ = nullptr;  // the input payload the output was made from
  std::shared_ptr<const StereoGeometry> truth_, output_;
  std::uint64_t frames_ = 0;
};

}  // namespace visionpipe::calib

// geometry.head_transform — the service-robot paper's head transform (its Eqs. 7-8): the pan and
// tilt encoder angles of the robot's head turned into the transform of the head's stereo camera
// into the head (neck) frame, as a dynamic edge of the frame tree.
//
// Purpose: the paper's binocular frame O''X''Y''Z'' sits on its left camera; at pan = tilt = 0 it is
//          the head frame O'X'Y'Z' shifted by offset_m (the paper: -6 cm along X). Both are optical
//          frames (x right, y down, z forward). For encoder angles tilt α and pan θ the camera's
//          points are, in the head frame,
//            p_head = R_pan(θ) · (R_tilt(α) · p_camera + offset_m)   (head_kinematics.hpp),
//          R_tilt a turn about x (positive: the head looks down, a point ahead moves to +y, down),
//          R_pan a turn about y (positive: the head turns left, a point ahead moves to -x). The
//          tilt axis passes through the camera (the offset is along x), so the tilt moves no
//          origin. The stage emits this transform (from camera_frame to head_frame) at each
//          encoder timestamp; geometry.transform takes it in its `transforms` input, and the
//          static head -> body edge (where the neck is on the robot) is a `frames:` entry, so no
//          stage chains matrices by hand. The paper's worked example (α = 45°, θ = 0, the mark at
//          [1.4 0.2 118.9] cm) gives x' = -4.6 and z' = 83.9 cm as printed; y' = 84.2 cm here where
//          the paper prints 88.5 (its equations are lost from the text we have; 84.2 is what a
//          rotation of that point by 45° gives, its length kept).
// Ports:   pan (scalar, exact): the neck encoder's pan angle θ, in angle_unit.
//          tilt (scalar, exact): the head encoder's tilt angle α, in angle_unit.
//          A timed encoder source at its own rate feeds both (sim.signal; no reader of recorded
//          scalar streams exists yet); a call needs both at one timestamp (give one of them
//          `policy: nearest` for unsynchronised streams).
//          transform (output): camera_frame -> head_frame.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.head_transform`.
// Errors:  configure: camera_frame or head_frame empty or equal, offset_m not 3 values, limits out
//          of range (file:line:key);
//          process (names node and frame): an angle whose unit is neither empty nor angle_unit, a
//          non-finite angle, or one beyond max_pan / max_tilt (an encoder fault, not a pose).
//
//   frames:
//     - {child: head, parent: body, translation: [0.13, 0, 1.20], rpy_deg: [-90, 0, -90]}
//   nodes:
//     - id: head
//       stage: geometry.head_transform
//       params: {camera_frame: head_left, head_frame: head}
//       inputs: {pan: pan_encoder.value, tilt: tilt_encoder.value}
//     - id: to_body
//       stage: geometry.transform
//       params: {target_frame: body, source_frame: head_left}
//       inputs: {points: triangulate.points, transforms: [head.transform]}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::geometry {

class HeadTransform final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.head_transform";
  static constexpr std::string_view kSummary =
      "pan/tilt encoder angles of the robot head as the stereo camera -> head transform (service-robot Eqs. 7-8)";
  static constexpr InputPort<Scalar> kPan{"pan", "neck pan angle θ (positive: the head turns left), in angle_unit"};
  static constexpr InputPort<Scalar> kTilt{"tilt", "head tilt angle α (positive: the head looks down), in angle_unit"};
  static constexpr OutputPort<RigidTransform> kTransform{"transform", "camera_frame -> head_frame"};

  struct Params {
    std::string camera_frame;
    std::string head_frame;
    std::vector<double> offset_m = {-0.06, 0.0, 0.0};
    std::string angle_unit = "deg";
    double max_pan_deg = 180.0;
    double max_tilt_deg = 90.0;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kPan).input(kTilt).output(kTransform)
        .metric("transforms_count", "count", MetricGoal::kNone, "transforms emitted (encoder samples)")
        .metric("max_abs_pan_deg", "deg", MetricGoal::kNone, "largest |pan| read")
        .metric("max_abs_tilt_deg", "deg", MetricGoal::kNone, "largest |tilt| read");
  }
  explicit HeadTransform(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  double angle_deg(const Scalar& angle, const char* what, double limit_deg, std::uint64_t frame) const;

  Params params_;
  std::uint64_t transforms_ = 0;
  double max_pan_deg_ = 0, max_tilt_deg_ = 0;
};

}  // namespace visionpipe::geometry

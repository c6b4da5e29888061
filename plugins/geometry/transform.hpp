// geometry.transform — 3-D points (and a pose) expressed in another frame through the frame tree.
//
// Purpose: the points arrive in the frame they name (Points3D::frame: a camera, a pair's rectified
//          frame); this stage looks up the transform from that frame to `target_frame` in the
//          pipeline's frame tree (the top-level `frames:` block, README "Frame tree") at the
//          call's timestamp, and emits the same points, ids kept (and their covariance, turned:
//          R S R^T), in target_frame. No stage
//          chains matrices by hand: the tree does (frames.hpp, FrameTree::lookup).
// Dynamic edges: the `transforms` array input takes any number of transform streams (an IMU's
//          attitude imu -> world, a robot pose body -> world). Each call's packets, matched to the
//          call's timestamp by the input's policy (default latest; `interpolate` blends the two
//          around the timestamp: slerp and linear translation; `nearest` takes the closest), join
//          the tree for that call. An edge both declared static and given here is an error naming
//          both frames. max_transform_age_ms reports the largest distance from a call's
//          timestamp to a dynamic sample that was held rather than matched at the timestamp.
// Ports:   points (points3d, exact, required): the points; their frame must be named.
//          pose (transform, exact, optional): a pose, frame from_frame in frame to_frame; the
//          output pose is from_frame in target_frame.
//          transforms (transform array, latest, optional): dynamic transforms of the tree.
//          points / pose (outputs): the same in target_frame.
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.transform`.
// source_frame (optional): the frame the points must arrive in. Validate then checks that a chain
//          of the tree joins it to target_frame (a gap is an error at file:line:col), and the run
//          refuses points in another frame.
// Errors:  validate: target_frame or source_frame not a frame of the pipeline's tree, or no chain
//          of the tree joining them (file:line:col);
//          process (the run names node and frame index): points or pose naming no frame, points
//          in another frame than source_frame, no
//          chain from their frame to target_frame (naming both), a dynamic transform naming no
//          frame, giving a frame a second parent, closing a cycle or doubling a static edge, a
//          declared dynamic edge on the chain without a sample.
//
//   frames:
//     - {child: pair0, parent: body, translation: [0.1, 0.05, 0], rpy_deg: [-90, 0, -90]}
//   nodes:
//     - id: to_body
//       stage: geometry.transform
//       params: {target_frame: body, source_frame: pair0}
//       inputs: {points: triangulate.points}
#pragma once

#include <cstdint>
#include <string>

#include <visionpipe/visionpipe.hpp>

#include "dynamic_transforms.hpp"

namespace visionpipe::geometry {

class TransformStage final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.transform";
  static constexpr std::string_view kSummary =
      "3-D points (and a pose) moved into another frame through the pipeline's frame tree";
  static constexpr InputPort<Points3D> kPoints{"points", "points in the frame they name"};
  static constexpr InputPort<RigidTransform> kPose{"pose", "a pose (from_frame in to_frame) to express in target_frame",
                                                   false};
  static constexpr const InputPort<RigidTransform>& kTransforms = kDynamicTransforms;
  static constexpr OutputPort<Points3D> kPointsOut{"points", "the points in target_frame"};
  static constexpr OutputPort<RigidTransform> kPoseOut{"pose", "the pose's frame in target_frame"};

  struct Params {
    std::string target_frame;
    std::string source_frame;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract() {
    return Contract{}.input(kPoints).input(kPose).input(kTransforms).output(kPointsOut).output(kPoseOut)
        .metric("calls_count", "count", MetricGoal::kNone, "calls (packets of points transformed)")
        .metric("points_count", "count", MetricGoal::kNone, "points transformed")
        .metric("poses_count", "count", MetricGoal::kNone, "poses transformed")
        .metric("max_transform_age_ms", "ms", MetricGoal::kLower,
                "largest distance from a call's timestamp to a dynamic transform held, not matched at it");
  }
  explicit TransformStage(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  RigidTransform lookup(const std::string& source, std::int64_t timestamp_ns, const char* what);

  Params params_;
  FrameTree tree_;  // the pipeline's, plus each call's dynamic samples
  std::uint64_t calls_ = 0, points_ = 0, poses_ = 0;
  std::int64_t max_age_ns_ = 0;
};

}  // namespace visionpipe::geometry

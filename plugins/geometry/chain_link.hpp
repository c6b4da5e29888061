// geometry.chain_link — one link of a master -> slave localization chain (the RGB-D + IMU
// cooperative localization paper's Eqs. 15-18): a robot whose position another robot measured,
// and whose attitude its own IMU gives, expresses what it measures in the reference frame.
//
// Purpose: robot 1 (the master) localizes robot 2 in the world frame; robot 2 localizes robot 3
//          (and robot 1) in its own camera frame. This stage builds robot 2's pose in the world:
//          rotation = its IMU's orientation (imu.attitude's `orientation`, IMU -> world; with
//          imu.attitude's `planar` the paper's roll = pitch = 0), turned through the frame tree's
//          static edge between the IMU's frame and body_frame when they differ; translation = the
//          point with id observer_id of `observer` (the previous link's measurement of this robot's
//          reference point, body_frame's origin). It sets that pose as the dynamic edge
//          body_frame -> target_frame of its copy of the pipeline's frame tree and moves `points`
//          (in a frame under body_frame: a camera of the robot) to target_frame through the tree.
//          The next robot's position is then an id of the output, so links chain for any number
//          of robots; the pose is an output too (a dynamic edge for other stages).
// Covariance: the output's is what the measurement's, the observer's position's and the attitude's
//          uncertainty make: R S R^T (the measurement, turned) + S_observer (the observer's
//          position's covariance, when given) + [d]x (s^2 I) [d]x^T, d = the point minus the observer
//          (target_frame), s = attitude_sigma_deg: a small turn dtheta of the observer moves the
//          point by dtheta x d. So the chain's covariance grows along it, as its error does.
// The master: the chain's first robot is at a known place (known_position_m, the world's origin
//          when robot 1's frame is the world) instead of measured; its link then carries only its
//          IMU's attitude and its own measurements' covariance, and `observer` stays unconnected.
// Ports:   observer (points3d, exact, optional): the previous link's measurements in target_frame;
//          the point with id observer_id is this robot. A call whose packet lacks that point gives no
//          output (counted: no_observer_count). orientation (transform, latest): the robot's IMU orientation,
//          IMU frame -> target_frame. points (points3d, exact): what the robot measured, in a
//          frame under body_frame. Outputs: points (target_frame, ids and covariance), pose
//          (transform body_frame -> target_frame).
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe geometry.chain_link`.
// Errors:  validate: target_frame or body_frame not a frame of the tree (file:line:col).
//          process (names the frame): observer points in another frame than target_frame, an
//          orientation into another frame than target_frame or from a frame the tree does not
//          join to body_frame by static edges, points naming no frame or a frame the tree does not
//          join to body_frame.
//
//   frames:
//     - {rig: ../../share/rigs/cooperative_rgbd.yaml, prefix: r2/, parent: r2/body}
//     - {child: r2/body, parent: world, dynamic: true}
//   nodes:
//     - id: link2
//       stage: geometry.chain_link
//       params: {target_frame: world, body_frame: r2/body, observer_id: 1, attitude_sigma_deg: 0.5}
//       inputs: {observer: to_world1.points, orientation: attitude2.orientation, points: locate2.points}
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

namespace visionpipe::geometry {

class ChainLink final : public Stage {
 public:
  static constexpr std::string_view kName = "geometry.chain_link";
  static constexpr std::string_view kSummary =
      "a robot localized by another, turned by its own IMU, expresses what it measures in the reference frame (master -> slave chain)";
  static constexpr InputPort<Points3D> kObserver{
      .name = "observer", .doc = "the previous link's measurements in target_frame (this robot: observer_id)", .required = false};
  static constexpr InputPort<RigidTransform> kOrientation{
      .name = "orientation", .doc = "this robot's IMU orientation, IMU frame -> target_frame", .policy = InputPolicy::latest()};
  static constexpr InputPort<Points3D> kPoints{"points", "what this robot measured, in a frame under body_frame"};
  static constexpr OutputPort<Points3D> kPointsOut{"points", "the measurements in target_frame, covariance composed"};
  static constexpr OutputPort<RigidTransform> kPose{"pose", "this robot's pose, body_frame -> target_frame"};

  struct Params {
    std::string target_frame = "world";
    std::string body_frame;
    int observer_id = 0;
    double attitude_sigma_deg = 0;
    std::vector<double> known_position_m;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit ChainLink(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  Metrics metrics() const override;

 private:
  Params params_;
  FrameTree tree_;
  std::uint64_t calls_ = 0, linked_ = 0, points_ = 0, no_observer_ = 0;
};

}  // namespace visionpipe::geometry

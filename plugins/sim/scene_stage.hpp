// sim.scene — renders a synthetic scene for a camera rig, frame by frame, with exact ground truth.
//
// Purpose: frames whose true depth, disparity and target positions are known exactly, for accuracy
// tests of every other stage. A source: no inputs; ends after the scene's `frames` (or the `frames`
// parameter). Deterministic: the same scene file and seed give bit-identical outputs on any thread
// count (and any IEEE-754 machine: pixel maths uses only basic operations, see detmath.hpp).
//
// Ports (all outputs). A rig has N cameras and M stereo pairs, so the per-camera and per-pair
// ports are arrays: `scene.image.k` is camera k of `rig.cameras`, `scene.disparity.k` pair k of
// `rig.stereo_pairs`; their sizes are the scene's (known at open; an element the scene does not
// have is an error naming it). The former fixed ports `image0`..`image7` etc. are accepted for
// one release as `image.0`..., with a `deprecated` warning.
//   image.k               image      8-bit BGR (CV_8UC3), or grey (CV_8UC1) for `mono` cameras
//   depth.k               image      CV_32FC1 z-depth (optical-axis distance) in metres, 0 = no surface
//   disparity.k           disparity  per `rig.stereo_pairs` entry: exact f*B/Z of the left view,
//                                     Disparity::kInvalid where no surface; min_disparity 0,
//                                     num_disparities = ceil(largest disparity) + 1 (a pinhole
//                                     pair's; not the images' disparity for refracted views);
//                                     no packet for a pair of fisheye cameras (their views are
//                                     not row-aligned until rectified)
//   boxes.k               detections visible-pixel bounding box of each target (label = object
//                                     index, label_name = object name, score 1)
//   positions.k           points3d   target origins in camera k's optical frame (ids = object index)
//   positions_world        points3d   target origins in the world frame
//   positions_body         points3d   target origins in the rig's body frame
//   rig_pose               transform  body -> world
//   target_pose_body.k     transform  object k -> body (from_frame = the object's name, to_frame
//                                     body): its orientation and origin on the robot, for scoring an
//                                     angle; k is the object's index in the scene file (as a box's
//                                     label and a position's id), emitted for targets only
//   imu                    imu        the IMU's roll/pitch/yaw, rates and specific force (+ bias, noise):
//                                     one per frame, or, with imu.rate_hz, at that rate on its own
//                                     timestamps between the frames (a timed source, see below)
//   environment            metrics    pressure_pa, water_depth_m, underwater (0/1)
//   pressure               scalar     with water.pressure: the body's pressure in bar (+ noise), at
//                                     water.pressure.rate_hz on its own timestamps, as the IMU
//   truth                  sim.truth  all of the above in one packet (truth.hpp)
// Targets are all objects except planes, unless `target:` says otherwise. Depth and disparity come
// from the pixel centre's ray (never averaged across an edge); a box covers whole pixels whose
// centre ray hits the object (pixel k spans [k - 0.5, k + 0.5]).
//
// Contract: ports, parameters (defaults, ranges, units) and metrics are printed from the code:
//           docs/stages.md, or `visionpipe describe sim.scene`.
//
//   - id: scene
//     stage: sim.scene
//     params: {scene: ../../share/scenes/static_target.yaml}
//
// Scene file. Lengths in metres, angles in degrees, colours [r, g, b] in 0..255 (or a name: black,
// white, grey, red, green, blue, yellow, orange, cyan, magenta). Unknown keys are errors. World and
// body frames: x forward, y left, z up. A camera's pose is the pose of its view frame, which looks
// along +x with z up; its optical frame is OpenCV's (x right, y down, z forward).
//   name, description: text
//   fps: 10            frame k is at time k / fps
//   frames: 1
//   seed: 1
//   background: [r, g, b]                 colour of rays that hit nothing
//   light: {direction: [x, y, z] (towards the light, world), ambient: 0.35, diffuse: 0.65}
//   photometric:                          all off by default
//     noise_sigma: 0                      Gaussian noise, grey levels
//     blur_sigma: 0                       Gaussian blur, pixels
//     underwater: false | {attenuation: [r, g, b] (1/m), water_color: [r, g, b]}
//                                         I = J exp(-a d) + W (1 - exp(-a d)), d = ray length
//     through_glass: false | {transmittance: 0.92, tint: [r, g, b], reflection: 0.03,
//                             reflection_color: [r, g, b]}   a flat port; rays are not bent
//   water: {surface_z: 0, density: 1000, air_pressure: 101325}   for the pressure outputs
//     underwater_look: everywhere | below_surface   where photometric.underwater applies: every
//                                         camera, or only cameras whose centre is below surface_z
//     flat_port_refraction: false         a submerged camera's rays bend at a thin flat port at its
//     refractive_index: 1.333              centre (Snell; renderer.hpp): no pinhole image under water
//     pressure: {rate_hz, noise_pa: 0}    the `pressure` port at its own rate
//   imu: {angle_noise_deg: 0, gyro_noise: 0 (rad/s), accel_noise: 0 (m/s^2),
//         rate_hz: 0 (0 = one sample per frame; else sample j at j / rate_hz, up to the last frame),
//         pose: {position, roll_deg, pitch_deg, yaw_deg} (IMU in the body frame; samples then name
//         frame "imu", else "body"), gyro_bias: [x, y, z] (rad/s), accel_bias: [x, y, z] (m/s^2)}
//   rig:
//     pose | trajectory                   body in world (default: identity)
//     cameras:                            one or more
//       - name: left
//         intrinsics: {fx, fy, cx, cy, width, height}        required, pixels
//         distortion: {k1, k2, p1, p2, k3}                   optional, OpenCV's model
//         model: pinhole | fisheye                           default pinhole (Brown-Conrady
//                                         `distortion`); fisheye = equidistant, cv::fisheye's
//                                         model (camera_model.hpp), with
//         fisheye: {k1, k2, k3, k4}                          its coefficients (default 0),
//                                         each in [-1, 1]; only with model: fisheye
//         mount: body | world | <object>                     default body
//         pose: {position: [x, y, z], roll_deg, pitch_deg, yaw_deg}
//               or {position, look_at: [x, y, z], up: [0, 0, 1]}    in the mount's frame
//         mono: false, gain: 1, bias: 0 (grey levels)        per-camera brightness
//     stereo_pairs: [{left: name, right: name}]              must be rectified: equal intrinsics,
//                                         no distortion, parallel, right camera at +x of the left;
//                                         or two fisheyes with equal intrinsics and k1..k4,
//                                         parallel, right at +x (no disparity truth)
//   or rig: {file: rig.yaml, pose | trajectory}   the cameras and stereo_pairs from a rig file
//                                         (relative to the scene; `rig:` with cameras and
//                                         stereo_pairs as above, e.g. share/rigs/panoramic.yaml),
//                                         the body's place in the world from the scene
//   objects:
//     - name: ball
//       type: sphere (radius) | box (size: [x, y, z]) | cylinder (radius, height; axis = local z)
//             | plane (local z = 0, normal +z; extent: [w, h] for a rectangle, else infinite)
//       mount: world | body | <object declared earlier>      default world
//       pose | trajectory                                    in the mount's frame
//       target: true (false for planes)
//       material:
//         color: [r, g, b]
//         lit: true                       false = flat colour, no shading
//         texture: {type: solid | checker | noise | checker_noise, size: 0.1 (checker cell),
//                   color2: [r, g, b], scale: 0.02 (noise feature size), octaves: 3,
//                   amount: 0.5 (noise on checker)}       3-D value noise, object frame
//         marks: [{direction: [x, y, z] (object frame), angle_deg: 15, color: [r, g, b]}]
//                                         coloured caps: surface points within the cone
// Trajectories (the pose over time):
//   {type: waypoints, points: [[x, y, z], ... | {position, roll_deg, pitch_deg, yaw_deg, t}]}
//       without t: waypoint k at frame k; with t (seconds, increasing): linear interpolation in
//       position and roll/pitch/yaw; holds the first/last pose outside the range
//   {type: circle, center, radius, turns (over the scene's or segment's frames) | period_s,
//    start_deg, facing: fixed | center | outward | tangent, roll_deg, pitch_deg, yaw_deg}
//       in the mount's x-y plane at the centre's height; negative turns go clockwise
//   {type: random, min: [x, y, z], max: [x, y, z], seed, hold_frames: 1, yaw_deg: a | [lo, hi],
//    roll_deg, pitch_deg}    uniform in the box, a new draw every hold_frames frames
//   {type: sequence, segments: [{frames: N, pose | trajectory}, ...]}   one after another, each
//       with its own local frame count and time; after the last, the last one continues
//   any trajectory may add wobble: {roll_deg, pitch_deg, yaw_deg, period_s}   sinusoidal, on top
// IMU rates come from central differences over 1 ms of the IMU's own pose (forward ones at time 0,
// where the motion starts): errors are the O(h^2) truncation (rates: h^2/6 of the third derivative,
// force: h^2/12 of the fourth; 1e-6 m/s^2 on a 2 m circle at 1.6 rad/s, 1e-5 under a fast wobble)
// and exact within a waypoint segment (constant velocity); trajectories that jump (random,
// sequence boundaries, waypoint corners) give meaningless rates within 1 ms of the jump.
// Time: a timed source. Frame k is stamped k / fps; with imu.rate_hz, IMU sample j is stamped
// j / rate_hz (up to the last frame's time) and next_timestamp_ns is the earlier of the next frame
// and the next sample: a call emits the frame's ports, the imu port, or both when they coincide.
//
// `first_frame` starts the run at a later frame of the scene (stamped at its own time, first_frame
// / fps; the IMU from the first sample at or after it): one part of a scenario, e.g. the circling
// of share/scenes/panoramic_robot.yaml (frames 80-159; pipelines/panoramic/trajectory.yaml).
// Parameters that change the scene without editing it (for `visionpipe sweep`): `offset_object`
// names an object whose trajectory is moved by `offset_m` (x, y, z in its mount's frame; objects
// mounted on it move with it), e.g. a target's distance from the cameras. `wobble_object` names one
// that rocks by `wobble_deg` (roll, pitch, yaw amplitudes) over `wobble_period_s`, replacing its
// trajectory's wobble: a robot tilting in the waves (three-robots-tilted.yaml).
//
// Random starts (for `visionpipe sweep --repeat N`, the service-robot paper's Table 2):
// (start_jitter.hpp; sim.odometry takes the same parameters and, given the same seed, drives the
// same path.) `start_jitter_m` [x, y, z] and `start_yaw_jitter_deg` move the FIRST waypoint of a `waypoints` rig
// trajectory by a uniform offset in [-jitter, +jitter] per axis (world frame) and its yaw by one in
// [-yaw jitter, +yaw jitter], drawn from the scene's seed (the `seed` parameter when set), so each
// seed is one start; the later waypoints stay, so the path converges on the same goal. Any other
// rig trajectory (a pose, a circle, random, a sequence) refuses a non-zero jitter at open.
//
// Several robots in one scene (the cooperative paper's master and slaves): `body_object` puts the
// rig on an object of the scene instead of on the rig's own pose: the body follows that object's
// trajectory (the object must be mounted on the world, and the rig must have no pose of its own),
// the object stops being a target (it is the observer), and the IMU, rig_pose, positions_body and
// target_pose_body are that robot's. `frame_prefix` goes before every frame name the scene gives
// (cameras, body, imu: "r2/" makes r2/rgb1, r2/body), so that one pipeline can hold a sim.scene
// per robot on the same scene file, each robot's frames apart in one frame tree (the frames
// block's `{rig: file, prefix: r2/, parent: r2/body}`).
//
// Limitations: no shadows, reflections or refraction; one directional light; depth is z-depth, not ray length.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <visionpipe/visionpipe.hpp>

#include "scene.hpp"
#include "simulator.hpp"
#include "start_jitter.hpp"
#include "truth.hpp"

namespace visionpipe::sim {

class SceneStage final : public Stage {
 public:
  static constexpr std::string_view kName = "sim.scene";
  static constexpr std::string_view kSummary =
      "renders a synthetic scene for a camera rig with exact depth, disparity and target ground truth";

  // One element per camera (in `rig.cameras` order) or per stereo pair (in `rig.stereo_pairs`
  // order). `scene.image0` (the former fixed ports) still means `scene.image.0`, with a warning.
  static constexpr OutputPort<Image> kImage{"image", "image of camera k", true, true};
  static constexpr OutputPort<Image> kDepth{"depth", "z-depth of camera k (CV_32F, m, 0 = none)", true, true};
  static constexpr OutputPort<Disparity> kDisparity{"disparity", "exact disparity of stereo pair k (left view)", true, true};
  static constexpr OutputPort<Detections> kBoxes{"boxes", "visible target boxes in camera k", true, true};
  static constexpr OutputPort<Points3D> kPositions{"positions", "target positions in camera k's optical frame", true, true};
  static constexpr OutputPort<Points3D> kPositionsWorld{"positions_world", "target positions in the world frame"};
  static constexpr OutputPort<Points3D> kPositionsBody{"positions_body", "target positions in the body frame"};
  static constexpr OutputPort<RigidTransform> kRigPose{"rig_pose", "rig pose, body -> world"};
  // One element per object of the scene file (k = object index); targets only are emitted.
  static constexpr OutputPort<RigidTransform> kTargetPoseBody{"target_pose_body", "pose of target k in the body frame, object -> body",
                                                              true};
  static constexpr OutputPort<ImuSample> kImu{"imu", "IMU sample of the body"};
  static constexpr OutputPort<Metrics> kEnvironment{"environment", "pressure_pa, water_depth_m, underwater"};
  static constexpr OutputPort<Scalar> kPressure{"pressure", "the body's pressure reading (bar), at water.pressure.rate_hz"};
  static constexpr OutputPort<FrameTruth> kTruth{"truth", "all ground truth of the frame"};

  struct Params {
    std::string scene;
    int frames = 0;
    int first_frame = 0;
    int seed = -1;
    std::string antialias = "edges";
    int samples = 2;
    std::string offset_object;
    std::vector<double> offset_m = {0, 0, 0};
    std::vector<double> start_jitter_m = {0, 0, 0};  // start_jitter.hpp
    double start_yaw_jitter_deg = 0;
    std::string body_object;
    std::string frame_prefix;
    std::string wobble_object;
    std::vector<double> wobble_deg = {0, 0, 0};
    double wobble_period_s = 3;
    static void declare(ParamBinder<Params>& b);
  };

  static Contract contract();
  explicit SceneStage(const Params& params) : params_(params) {}
  void open(const OpenContext& ctx) override;
  void process(ProcessContext& ctx) override;
  std::optional<std::int64_t> next_timestamp_ns() override;
  Metrics metrics() const override;

 private:
  void emit_frame(ProcessContext& ctx, int frame);
  void ride_on_object(Scene& scene) const;
  std::int64_t frame_timestamp_ns(int frame) const;
  // A stream sampled at its own rate beside the frames (the IMU, the pressure sensor): sample j
  // is stamped j / rate_hz, from the first at or after the run's first frame up to its last frame.
  struct RateStream {
    double rate_hz = 0;  // 0: no stream of its own
    std::uint64_t next = 0;
    std::int64_t timestamp_ns(std::uint64_t sample) const;
    bool pending(std::int64_t last_frame_ns) const;
  };
  bool pending(const RateStream& stream) const;

  Params params_;
  std::unique_ptr<Simulator> simulator_;
  int frames_ = 0;
  int next_frame_ = 0;
  RateStream imu_stream_, pressure_stream_;
  double antialiased_fraction_sum_ = 0;
};

}  // namespace visionpipe::sim

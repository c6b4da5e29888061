# Three-robot chained localisation (the RGB-D + IMU cooperative localisation paper, section 5.2,
# Tables 5-6): robot 1 (the master, the world frame) locates robot 2 with its RGB-D camera; robot 2,
# placed by that measurement and turned by its own IMU's attitude, locates robot 1 and robot 3 in
# its camera frame; geometry.chain_link puts them in the world through the frame tree (link1: robot
# 1 at its known place, the world's origin; link2: robot 2 where link1 put it). Synthetic
# scene share/scenes/cooperative_three_robots.yaml, exact ground truth.
#
#   scene1 (robot 1's view) ─ sensor1 ─ correct1 ─ locate1 ─ link1 (robot 1 at the origin, turned by attitude1) ─ robot 2 (id 1)
#   scene1.imu ─ attitude1                                        │
#   scene2 (robot 2's view) ─ sensor2 ─ correct2 ─ locate2 ─ link2 (robot 2 at link1's id 1, turned by attitude2)
#   scene2.imu ─ attitude2 ─────────────────────────────────────────┘  ─ robot 1 (id 0), robot 3 (id 2) in the world
#
# Each robot's frames are its own: sim.scene's frame_prefix r1/, r2/ and the frames block's rig
# entries with the same prefixes (r1/rgb1, r1/depth1 on r1/body; r2/... on r2/body). Detection: the
# renderer's boxes (as two-robots.yaml). Depth as two-robots.yaml: underwater bias, noise, holes,
# the fitted linear correction, the median of the box's central 20 %, the radius along the ray.
# Attitude: imu.attitude (complementary filter) on each robot's 100 Hz IMU, started at rest at the
# deployment's known headings (robot 1: 0 deg, robot 2: 180 deg; gravity gives no yaw); robot 2's
# yaw then rests on its gyro (a 0.001 rad/s bias the filter does not know: 0.34 deg over the run).
# Covariance: locate's (the depth's standard error, at least 1 mm, and half a pixel across),
# turned; each link adds a 0.5 deg attitude uncertainty (attitude_sigma_deg) over its lever, link2
# also robot 2's position's; eval.position scores it against the errors (mean_nees: 3 when right).
#
# Tables 5-6 form (errors in the world = robot 1's frame, over the frames each robot is seen in;
# the paper's on real robots in a pool, ours on the synthetic scene; X, Y horizontal, Z up):
#                     Table 5: mean |e| X / Y (mm)      Table 6: mean error (mm)   ours: max   frames
#   robot   seen by      paper        ours               paper      ours (3-D)      (mm)
#   1       robot 2    30 / 28     0.13 / 0.19             41         2.75          3.38       23
#   2       robot 1    40 / 29     1.28 / 2.87             49         3.55          5.43       60
#   3       robot 2    47 / 36     3.09 / 5.57             59         6.47          7.70       22
# The error grows along the chain as in the paper (3.55 -> 6.47 mm): robot 3's is robot 2's
# position error (robot 1's depth bias, ~1 mm, and its yaw drifting on the gyro bias: 0.001 rad/s
# over 6 s at 0.8 m, up to 4.8 mm along y by the end) plus robot 2's own yaw drift over the 0.8 m
# to robot 3 (x: 3.1 mm) plus robot 3's own measurement (~1 mm). Robot 1's 2.7 mm are vertical:
# robot 2's pitch, initialised from one accelerometer sample (init_samples 1, so that frame 0
# has an attitude) and settling with the filter's 2 s time constant (7 mm at frame 0, 3 mm by
# frame 20). Boxes cut by the image border are dropped (depth.at_detections border_margin_px):
# with them, robots leaving and entering robot 2's view were 0.1-0.2 m off.
# Robot 2 tilting (three-robots-tilted.yaml: roll 7.8, pitch 5.1 deg, the paper's largest): full
# attitude, robot 1 2.81 / robot 3 5.93 mm mean; planar (three-robots-tilted-planar.yaml,
# Assumption I): 40.8 / 49.7 mm mean, 68.6 / 72.0 mm max, almost all vertical.
# Covariance against the errors (eval.position's mean NEES, 3 when exact): robots 1 / 2 / 3 0.18 /
# 1.92 / 0.84, every frame within the 95 % bound (cautious: the 0.5 deg attitude sigma is above
# the filters' drift here); planar under tilt 21.7 / 29.9 (the tilt it drops is in no covariance).
# As three processes over DDS (three-robots-processes.yaml): the same figures, every metric equal.
# Bounds: tests/pipelines/cooperative/three_robots_test.cpp.
# Run: visionpipe run pipelines/cooperative/three-robots.yaml --output out/three-robots
name: cooperative-three-robots
description: master -> slave chain of three robots (RGB-D depth, IMU attitude, frame tree), one evaluation per robot
vars:
  depth_model: ../../share/depth/underwater-linear.yaml
  scene: ../../share/scenes/cooperative_three_robots.yaml
  rig: ../../share/rigs/cooperative_rgbd.yaml
frames:
  - {rig: ../../share/rigs/cooperative_rgbd.yaml, prefix: r1/, parent: r1/body}
  - {rig: ../../share/rigs/cooperative_rgbd.yaml, prefix: r2/, parent: r2/body}
  - {child: r1/body, parent: world, dynamic: true}
  - {child: r2/body, parent: world, dynamic: true}
nodes:
  - id: scene1
    stage: sim.scene
    params: {scene: "${scene}", body_object: robot1, frame_prefix: r1/}
  - id: scene2
    stage: sim.scene
    params: {scene: "${scene}", body_object: robot2, frame_prefix: r2/}

  - id: sensor1
    stage: depth.sensor_model
    params: {noise_model: quadratic, noise_k: 0.0012, max_range_m: 3.5, edge_threshold_m: 0.05,
             underwater: true, underwater_a: 0.778, underwater_b_m: 0.07289, seed: 12}
    inputs: {depth: scene1.depth.1}
  - id: correct1
    stage: depth.correct_linear
    params: {model: "${depth_model}"}
    inputs: {depth: sensor1.depth}
  - id: locate1
    stage: depth.at_detections
    params: {cameras: "${rig}", color_camera: r1/rgb1, depth_camera: r1/depth1, frame_prefix: r1/,
             statistic: median, window_fraction: 0.2, edge_threshold_m: 0.02, surface_offset_m: 0.175}
    inputs: {detections: scene1.boxes.0, depth: correct1.depth}
  - id: attitude1
    stage: imu.attitude
    params: {time_constant_s: 2, init_samples: 1, initial_yaw_deg: 0}
    inputs: {imu: {from: scene1.imu, policy: between}, at: scene1.image.0}
  - id: link1
    stage: geometry.chain_link
    params: {target_frame: world, body_frame: r1/body, observer_id: 0, known_position_m: [0, 0, 0], attitude_sigma_deg: 0.5}
    inputs: {orientation: attitude1.orientation, points: locate1.points}

  - id: sensor2
    stage: depth.sensor_model
    params: {noise_model: quadratic, noise_k: 0.0012, max_range_m: 3.5, edge_threshold_m: 0.05,
             underwater: true, underwater_a: 0.778, underwater_b_m: 0.07289, seed: 13}
    inputs: {depth: scene2.depth.1}
  - id: correct2
    stage: depth.correct_linear
    params: {model: "${depth_model}"}
    inputs: {depth: sensor2.depth}
  - id: locate2
    stage: depth.at_detections
    params: {cameras: "${rig}", color_camera: r2/rgb1, depth_camera: r2/depth1, frame_prefix: r2/,
             statistic: median, window_fraction: 0.2, edge_threshold_m: 0.02, surface_offset_m: 0.175}
    inputs: {detections: scene2.boxes.0, depth: correct2.depth}
  - id: attitude2
    stage: imu.attitude
    params: {time_constant_s: 2, init_samples: 1, initial_yaw_deg: 180}
    inputs: {imu: {from: scene2.imu, policy: between}, at: scene2.image.0}
  - id: link2
    stage: geometry.chain_link
    params: {target_frame: world, body_frame: r2/body, observer_id: 1, attitude_sigma_deg: 0.5}
    inputs: {observer: link1.points, orientation: attitude2.orientation, points: locate2.points}

  - id: robot1
    stage: eval.position
    params: {log_each_frame: false, truth_ids: [0]}
    inputs: {estimate: link2.points, truth: scene2.positions_world}
  - id: robot2
    stage: eval.position
    params: {log_each_frame: false, truth_ids: [1]}
    inputs: {estimate: link1.points, truth: scene1.positions_world}
  - id: robot3
    stage: eval.position
    params: {log_each_frame: false, truth_ids: [2]}
    inputs: {estimate: link2.points, truth: scene2.positions_world}

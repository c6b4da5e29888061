# Two-robot localisation (the RGB-D + IMU cooperative localisation paper, section 5.1, Table 4):
# robot 1 (the master, at the origin) locates robot 2 (the slave) at 30 positions with its RGB-D
# camera. Synthetic scene share/scenes/cooperative_two_robots.yaml, exact ground truth.
#
#   scene.depth.1 ─ sensor (underwater bias, noise, holes) ─ correct (fitted a, b) ─┐
#   scene.boxes.0 (robot 2's box in rgb1) ───────────────────────────────────── locate ─ to_body ─ evaluate
#                                                                  scene.positions_body ┘
#
# Detection: the renderer's boxes (scene.boxes.0), exact, so the figures below are the depth side's
# alone; two-robots-{hog,hogcn}.yaml take the box from the paper's HOG (+ CN) SVM detector (mean
# 12.9 / 12.4 mm, the box's offset). locate (depth.at_detections) registers the depth camera to
# the colour camera through the frame tree (R, T of share/rigs/cooperative_rgbd.yaml), takes the
# median depth of the central 20 % of the box (holes and edges out), puts the point on the box's
# viewing ray and adds the robot's radius (0.175 m) along it: the sphere's centre (the paper's
# reference point moved by [D/2 0 0], its Eq. 14). to_body moves it rgb1 -> body (Eq. 13) through
# the frame tree. The master is fixed and level here: the IMU's yaw (Eqs. 16-18) is the identity.
#
# Table 4 form (errors of robot 2's position in robot 1's body frame over the 30 positions; the
# paper's X, Y, Z are its camera's lateral, vertical and depth axes = our body y, z, x; the paper's
# figures underwater on real robots, ours on the synthetic scene, same sensor bias corrected):
#                                     paper (mm)                        ours (mm)
#   axis                        mean |e|   max |e|   std          mean |e|   max |e|   std
#   X lateral   (body y)         27.569    63.852   15.353           0.71      1.45    0.30
#   Y vertical  (body z)          9.292    30.395    8.883           0.71      1.17    0.28
#   Z depth     (body x)         30.272    37.151    2.438           1.00      1.50    0.26
# 3-D error: mean 1.46 mm, max 2.26 mm (the issue's goal: <= 20 mm). Without the depth correction
# (--set "correct.model=''"): mean 61.8 mm, max 132 mm. Mean in place of the median: 1.46 -> 1.65
# mm. The whole box in place of its central 20 % (window_fraction 1): 37.0 mm, the sphere's
# curvature putting the box's median depth behind its nearest point. The remaining errors are
# biases of about +1 mm per axis (the window's curvature, the box's whole-pixel edges), the depth
# noise (1.2 mm at 1 m) averaged over about 3400 pixels. The point's covariance (at least 1 mm
# along the ray, half a pixel across) against these errors: mean NEES 3.44 (3 when exact).
# Bounds: tests/pipelines/cooperative/
# two_robots_test.cpp.
# Run: visionpipe run pipelines/cooperative/two-robots.yaml --output out/two-robots
#      metrics.json: evaluate mean_error_mm, mean_abs_error_{x,y,z}_mm, max_abs_error_*, std_error_*
# Variants: two-robots-mean.yaml (mean depth), two-robots-uncorrected.yaml (no correction),
# two-robots-hog.yaml / -hogcn.yaml (detector boxes), side by side:
#   visionpipe compare pipelines/cooperative/two-robots*.yaml --report out/two-robots-compare
# Another fit: --var depth_model=out/fit/underwater-linear.yaml (depth-correction-fit.yaml's output).
name: cooperative-two-robots
description: robot 1 locates robot 2 with its RGB-D camera (registration, underwater correction, camera -> body), per-axis errors
vars:
  depth_model: ../../share/depth/underwater-linear.yaml
frames:
  - {rig: ../../share/rigs/cooperative_rgbd.yaml, parent: body}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/cooperative_two_robots.yaml}
  - id: sensor
    stage: depth.sensor_model
    params: {noise_model: quadratic, noise_k: 0.0012, max_range_m: 3.5, edge_threshold_m: 0.05,
             underwater: true, underwater_a: 0.778, underwater_b_m: 0.07289, seed: 12}
    inputs: {depth: scene.depth.1}
  - id: correct
    stage: depth.correct_linear
    params: {model: "${depth_model}"}
    inputs: {depth: sensor.depth}
  - id: locate
    stage: depth.at_detections
    params: {cameras: ../../share/rigs/cooperative_rgbd.yaml, color_camera: rgb1, depth_camera: depth1,
             statistic: median, window_fraction: 0.2, edge_threshold_m: 0.02, surface_offset_m: 0.175}
    inputs: {detections: scene.boxes.0, depth: correct.depth}
  - id: to_body
    stage: geometry.transform
    params: {target_frame: body, source_frame: rgb1}
    inputs: {points: locate.points}
  - id: evaluate
    stage: eval.position
    params: {log_each_frame: false}
    inputs: {estimate: to_body.points, truth: scene.positions_body}

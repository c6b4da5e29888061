# Service-robot paper, coarse (global) localization on the simulated scenario 4
# (share/scenes/service_robot.yaml): the ceiling camera's image is undistorted (image.undistort;
# this scene's ceiling camera has no lens distortion, so the maps are the identity here, a real
# ceiling camera's calibration file replaces the scene file), the head's red mark is found in HSV
# (detect.hsv, the settings of coarse-hsv.yaml), and its box centre is put on the horizontal plane
# at the mark's height in the room frame (geometry.ceiling_localize: the pinhole ray of the pixel,
# moved into `world` through the frame tree, cut with z = 1.273 m, the top face of the mark:
# head centre 1.12 + 0.148 + half the 0.01 thickness). The ceiling camera's pose is data, in the
# frames block: at (2.5, 2.0, 2.75) looking straight down, image top = room +x (optical x = -y,
# y = -x, z = -z of the room: rpy_deg [180, 0, -90]).
# Wheel odometry (sim.odometry: 50 Hz, the scene's true motion with a 2 % scale error and noise,
# from zero) is fused with these fixes (geometry.odometry_fusion: the heading of the odometry frame
# in the room fitted over the last 20 fixes, the position anchored on the newest fix), so the robot
# has a position at 50 Hz, between ceiling frames and while the mark is hidden, from the first fix
# on. fix_error scores the fixes, coarse_error the fused position at the images' timestamps, both
# against the renderer's head-mark position (object 2, its centre, 5 mm below the face seen: the
# z error includes that).
# Measured: the mark is in the ceiling view in 38 of 50 frames, 3 of them entering the view cut by
# the image border and dropped (their box centre is not the mark's; with border_margin_px: 0 they
# give 15-44 mm): 35 fixes, from frame 15 on. fix_error and coarse_error: mean 5.4 mm, max 7.0 mm,
# of which 5.0 mm is the z offset; horizontally mean |x| 1.2 mm, |y| 0.8 mm, max 4.6 mm. The fused
# heading offset is 30.02 deg (true: the robot starts at yaw 30, its odometry at 0); the odometry
# alone drifts 33 mm over the 1.56 m driven. In this scene the mark stays in view once it enters,
# so the position between fixes rests on odometry for 80 ms at most; a 1.5 s occlusion is in
# tests/plugins/geometry/odometry_fusion_test.cpp (at most 8.9 mm off during it).
#
#   scene -> undistort (image.undistort) -> mark (detect.hsv) -> locate (geometry.ceiling_localize)
#         -> fix_error (eval.position, truth scene.positions_world)
#   fuse -> top_view (eval.top_view: coarse_top_view.png, the path from above)
#   odometry (sim.odometry, 50 Hz) + locate -> fuse (geometry.odometry_fusion) -> coarse_error
#
#   build/bin/visionpipe run pipelines/service-robot/coarse.yaml --output out/service-robot/coarse
name: service-robot-coarse
description: >
  Coarse localization of the service robot from the ceiling camera (undistort, HSV head mark,
  pinhole ray cut with the mark's height plane in the room frame) fused with 50 Hz wheel odometry,
  errors against the true mark.
frames:
  - {child: ceiling, parent: world, translation: [2.5, 2.0, 2.75], rpy_deg: [180, 0, -90]}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/service_robot.yaml}
  - id: undistort
    stage: image.undistort
    params: {calibration: ../../share/scenes/service_robot.yaml, camera: ceiling}
    inputs: {image: scene.image.2}
  - id: mark
    stage: detect.hsv
    params: {hue: [170, 10], saturation: [150, 255], value: [100, 255], open_kernel_px: 3, close_kernel_px: 3,
             min_area_px: 10, max_regions: 1, label: 2, label_name: head_mark}
    inputs: {image: undistort.image}
  - id: locate
    stage: geometry.ceiling_localize
    params: {calibration: ../../share/scenes/service_robot.yaml, camera: ceiling, camera_frame: ceiling,
             target_frame: world, mark_height_m: 1.273, label: 2, id: 2}
    inputs: {detections: mark.detections}
  - id: fix_error
    stage: eval.position
    params: {truth_ids: [2], log_each_frame: false}
    inputs: {estimate: locate.points, truth: scene.positions_world}
  - id: odometry
    stage: sim.odometry
    params: {scene: ../../share/scenes/service_robot.yaml, rate_hz: 50, scale_error: 0.02, distance_noise: 0.01,
             yaw_noise_deg_per_m: 1.0, seed: 17}
  - id: fuse
    stage: geometry.odometry_fusion
    params: {target_frame: world, fix_id: 2, id: 2}
    inputs: {odometry: odometry.pose, fixes: locate.points}
  - id: coarse_error
    stage: eval.position
    params: {truth_ids: [2], log_each_frame: false}
    # At the images' timestamps (every fifth odometry sample shares one): the fused position there.
    inputs: {estimate: {from: fuse.position, policy: nearest, tolerance_ms: 1}, truth: scene.positions_world}
  # The path across the room from above: the fused positions (dots, 50 Hz) over the true head mark's
  # path (line); `visionpipe compare` shows it beside the other runs'.
  - id: top_view
    stage: eval.top_view
    params: {path: coarse_top_view.png, ids: [2]}
    inputs: {estimate: fuse.position, truth: {from: scene.positions_world, policy: nearest, tolerance_ms: 1}}

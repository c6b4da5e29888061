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
# coarse_error compares with the renderer's head-mark position (object 2, its centre, 5 mm below
# the face seen: the z error includes that). The mark is in the ceiling view in 38 of 50 frames;
# the other 12 are counted as missed (no odometry fusion yet: see the report of issue 17).
# Measured: 35 of 50 frames located (3 marks entering the view are cut by the image border and
# dropped: their box centre is not the mark's; with border_margin_px: 0 they give 15-44 mm), mean
# error 5.4 mm, max 7.0 mm, of which 5.0 mm is the z offset above; horizontally mean |x| 1.2 mm,
# |y| 0.8 mm, max 4.6 mm (tests/pipelines/service-robot).
#
#   scene -> undistort (image.undistort) -> mark (detect.hsv) -> locate (geometry.ceiling_localize)
#         -> coarse_error (eval.position, truth scene.positions_world)
#
#   build/bin/visionpipe run pipelines/service-robot/coarse.yaml --output out/service-robot/coarse
name: service-robot-coarse
description: >
  Coarse localization of the service robot from the ceiling camera: undistort, HSV head mark,
  pinhole ray cut with the mark's height plane in the room frame, error against the true mark.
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
  - id: coarse_error
    stage: eval.position
    params: {truth_ids: [2], log_each_frame: false}
    inputs: {estimate: locate.points, truth: scene.positions_world}

# Service-robot paper, precise localization with the head stereo pair (its section 2.3) on the
# simulated scenario 4 (share/scenes/service_robot.yaml), every frame: the chain of
# head_precise.yaml (rectify, the plate's green mark by colour, NCC with the left-right check around
# it, the median disparity of the mark, the head's pan/tilt transform into the robot frame), scored
# against the renderer's plate-mark position in the body frame (object 9); the plate's angle about
# the robot's vertical (mod 90 deg) against its true pose (object 8, angle_error).
# Measured: the mark in 48 of 50 frames, mean 3.1 mm, max 11.4 mm (2.4 m away at the start, where
# one pixel of disparity is 10 cm of depth); frames 26-49 (1.0-1.3 m) max 3.6 mm. Angle: 47 of 50
# frames, mean 0.95 deg, max 6.7 deg (far frames; at the table see hierarchical.yaml).
# The encoders are the ones of head-transform.yaml (sim.signal, 20 Hz: pan 0 deg, tilt 30 deg as the
# scene mounts the head cameras, 0.05 deg reading noise each).
#
#   scene.image.0/1 ─> precise (head_precise.yaml) ─> precise_error (eval.position, body frame)
#   pan_encoder, tilt_encoder (sim.signal, 20 Hz) ─┘
#
#   build/bin/visionpipe run pipelines/service-robot/precise.yaml --output out/service-robot/precise
name: service-robot-precise
description: >
  Precise localization of the service robot's plate mark with the head stereo pair (colour mark,
  NCC with a left-right check, head pan/tilt transform) in the robot frame, errors against the truth.
frames:
  - {child: head, parent: body, translation: [0.13, 0, 1.20], rpy_deg: [-90, 0, -90]}
  - {child: head_left, parent: head, dynamic: true}   # geometry.head_transform gives it
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/service_robot.yaml}
  - id: pan_encoder
    stage: sim.signal
    params: {start: 0, end: 0, noise_sigma: 0.05, unit: deg, count: 100, rate_hz: 20, seed: 71}
  - id: tilt_encoder
    stage: sim.signal
    params: {start: 30, end: 30, noise_sigma: 0.05, unit: deg, count: 100, rate_hz: 20, seed: 72}
  - id: precise
    subgraph: head_precise.yaml
    inputs: {left: scene.image.0, right: scene.image.1, pan: pan_encoder.value, tilt: tilt_encoder.value}
  - id: precise_error
    stage: eval.position
    params: {truth_ids: [9], log_each_frame: false}
    inputs: {estimate: precise.points_body, truth: {from: scene.positions_body, policy: nearest, tolerance_ms: 1}}
  - id: angle_error
    stage: eval.angle
    params: {period_deg: 90, frame: body}
    inputs: {estimate: precise.angle, truth: scene.target_pose_body.8}

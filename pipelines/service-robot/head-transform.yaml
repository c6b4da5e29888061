# Service-robot paper, precise stage: the head transform (its Eqs. 7-8). The stereo head's pan and
# tilt encoders are two timed streams at 20 Hz, their own rate beside the 10 Hz images (sim.signal:
# pan 0 deg, tilt 30 deg as the scene's head cameras are mounted, with 0.05 deg of Gaussian reading
# noise each); geometry.head_transform turns each pair of readings into the transform of the
# paper's binocular frame (its left camera, head_left, 6 cm along -x from the head's centre) into
# the head frame, a dynamic edge of the frame tree. The head frame sits on the body at the scene's
# head centre (0.13, 0, 1.20 m), optical axes along the body's (x forward, z up: rpy_deg
# [-90, 0, -90]); geometry.transform takes the encoder stream (latest sample at each image) and
# moves points from head_left into the body frame through the tree.
# The points here are the renderer's positions of the scene's six targets (the plate and its mark
# among them) in the head_left camera (scene.positions.0): this pipeline measures what the head
# transform and the encoders' noise add to a robot-frame position, not the stereo measurement (the
# plate mark triangulated from the head pair replaces scene.positions.0 once the precise stage's
# matcher is in). head_error scores against the renderer's body-frame positions. Measured (50
# frames x 6 targets): mean 1.06 mm, max 5.3 mm from the 0.05 deg noise; with exact encoders
# (--set pan_encoder.noise_sigma=0 --set tilt_encoder.noise_sigma=0) 1e-12 mm, so the transform,
# the paper's 6 cm offset and the signs agree with how the renderer mounts the cameras.
#
#   pan_encoder, tilt_encoder (sim.signal, 20 Hz) -> head (geometry.head_transform) ─┐
#   scene.positions.0 (head_left) ───────────────────────────────────────────────── to_body
#         (geometry.transform, target body) -> head_error (eval.position, truth scene.positions_body)
#
#   build/bin/visionpipe run pipelines/service-robot/head-transform.yaml --output out/service-robot/head
name: service-robot-head-transform
description: >
  The service robot's head pan/tilt encoders (20 Hz) as the stereo camera -> head transform of the
  frame tree; the plate's position moved from the head camera into the robot frame and scored.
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
  - id: head
    stage: geometry.head_transform
    params: {camera_frame: head_left, head_frame: head, offset_m: [-0.06, 0, 0]}
    inputs: {pan: pan_encoder.value, tilt: tilt_encoder.value}
  - id: to_body
    stage: geometry.transform
    params: {target_frame: body, source_frame: head_left}
    inputs: {points: scene.positions.0, transforms: [head.transform]}
  - id: head_error
    stage: eval.position
    params: {log_each_frame: false, per_frame_limit: 0}
    inputs: {estimate: to_body.points, truth: scene.positions_body}

# Service-robot paper, the whole approach (its section 2): coarse localization by the ceiling
# camera while the robot drives across the room, precise localization by the head stereo pair once
# it is near the table, in one pipeline. coarse.yaml (ceiling camera, HSV head mark, pinhole ray on
# the mark's plane, fused with 50 Hz odometry) runs all the time; its fused position's distance to
# the goal in front of the table (geometry.goal_distance, on the floor) is the reading of the
# runtime profiles (README "Runtime profiles"): below 0.5 m the profile `precise` opens the two
# gates (util.gate) in front of the head stereo chain (head_precise.yaml: rectify, colour mark, NCC
# with the left-right check, median disparity, head pan/tilt transform into the body frame), above
# 0.6 m (hysteresis 0.1 m) `coarse` closes them. While closed the head chain is skipped, so it costs
# nothing far from the table. The switch is the executor's: logged, counted in timing.json
# (profile_switch_count, profile_switches).
# coarse_error scores the fused coarse position against the true head mark (world frame),
# precise_error the plate mark in the robot frame against the truth (object 9, body frame), only on
# the frames the precise chain ran; success_limit_mm 20 is the paper's grasp accuracy (+-2 cm);
# angle_error the plate's angle about the robot's vertical (mod 90 deg) against its true pose,
# which a third gate lets through in the precise mode only.
# Measured (the scene's own start): one switch at 2.72 s (reading 0.497 m); the head chain on 22
# of 50 images; coarse max 7.0 mm; precise mean 2.2 mm, max 3.6 mm; angle mean 0.18 deg, max 0.94 deg.
#
#   coarse.yaml: scene -> undistort -> mark -> locate -> fix_error; odometry + locate -> fuse -> coarse_error
#   fuse -> to_goal (geometry.goal_distance) ══ profiles: select ══> gate_left, gate_right (util.gate)
#   scene.image.0/1 -> gate_left/right -> precise (head_precise.yaml) -> precise_error
#   pan_encoder, tilt_encoder (sim.signal, 20 Hz) -> precise
#
#   build/bin/visionpipe run pipelines/service-robot/hierarchical.yaml --output out/service-robot/hierarchical
name: service-robot-hierarchical
description: >
  Ceiling-camera coarse localization across the room, handed over by the distance to the goal
  (runtime profiles) to head-stereo precise localization at the table, in one pipeline.
extends: coarse.yaml
frames:
  - {child: head, parent: body, translation: [0.13, 0, 1.20], rpy_deg: [-90, 0, -90]}
  - {child: head_left, parent: head, dynamic: true}   # geometry.head_transform gives it
nodes:
  - id: to_goal
    stage: geometry.goal_distance
    params: {goal_m: [2.2, 2.0, 0], frame: world, id: 2, planar: true}
    inputs: {points: fuse.position}
  - id: gate_left
    stage: util.gate
    params: {type: image, open: false}
    inputs: {packets: scene.image.0}
  - id: gate_right
    stage: util.gate
    params: {type: image, open: false}
    inputs: {packets: scene.image.1}
  - id: pan_encoder
    stage: sim.signal
    params: {start: 0, end: 0, noise_sigma: 0.05, unit: deg, count: 100, rate_hz: 20, seed: 71}
  - id: tilt_encoder
    stage: sim.signal
    params: {start: 30, end: 30, noise_sigma: 0.05, unit: deg, count: 100, rate_hz: 20, seed: 72}
  - id: precise
    subgraph: head_precise.yaml
    inputs: {left: gate_left.packets, right: gate_right.packets, pan: pan_encoder.value, tilt: tilt_encoder.value}
  - id: precise_error
    stage: eval.position
    params: {truth_ids: [9], log_each_frame: false, success_limit_mm: 20}
    inputs: {estimate: precise.points_body, truth: {from: scene.positions_body, policy: nearest, tolerance_ms: 1}}
  # The plate's true pose passes only in the precise mode too, so that angle_error scores the frames
  # the head chain ran (a frame it ran and measured nothing is a miss).
  - id: gate_plate_truth
    stage: util.gate
    params: {type: transform, open: false}
    inputs: {packets: scene.target_pose_body.8}
  - id: angle_error
    stage: eval.angle
    params: {period_deg: 90, frame: body}
    inputs: {estimate: precise.angle, truth: gate_plate_truth.packets}
profiles:
  default: coarse
  select: {from: to_goal.distance, threshold: 0.6, hysteresis: 0.1, above: coarse, below: precise}
  coarse: {}
  precise:
    gate_left.open: true
    gate_right.open: true
    gate_plate_truth.open: true

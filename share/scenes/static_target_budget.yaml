# Scenario 1 for the error budget (pipelines/static-target/budget/): static_target.yaml with room
# behind the ball, so that sim.scene's offset_object/offset_m can move it from 0.5 m to 3 m in
# front of the pair: the wall at 4 m instead of 1.5 m, the cup beside the ball's path at 3.5 m
# instead of behind it at 1 m. Everything else (rig, ball, its 10 positions at 0.7 m) as there.
name: static-target-budget
description: static_target.yaml with the wall at 4 m and the cup at 3.5 m, for distance sweeps of the ball
fps: 10
frames: 10
seed: 1
background: [190, 200, 210]
light: {direction: [-0.4, 0.3, 0.87], ambient: 0.4, diffuse: 0.6}
rig:
  pose: {position: [0, 0, 0.30]}            # cameras 10 cm above the table top
  cameras:
    - name: left
      intrinsics: {fx: 3478.26, fy: 3478.26, cx: 1223.5, cy: 1023.5, width: 2448, height: 2048}
      pose: {position: [0, 0.05, 0]}        # body y is left
    - name: right
      intrinsics: {fx: 3478.26, fy: 3478.26, cx: 1223.5, cy: 1023.5, width: 2448, height: 2048}
      pose: {position: [0, -0.05, 0]}
  stereo_pairs:
    - {left: left, right: right}
objects:
  - name: ball
    type: sphere
    radius: 0.020
    trajectory:
      type: waypoints                     # waypoint k = frame k; y from +101.25 mm to -101.25 mm
      points:
        - [0.7, 0.10125, 0.30]
        - [0.7, 0.07875, 0.30]
        - [0.7, 0.05625, 0.30]
        - [0.7, 0.03375, 0.30]
        - [0.7, 0.01125, 0.30]
        - [0.7, -0.01125, 0.30]
        - [0.7, -0.03375, 0.30]
        - [0.7, -0.05625, 0.30]
        - [0.7, -0.07875, 0.30]
        - [0.7, -0.10125, 0.30]
    material:
      color: [250, 130, 30]
      texture: {type: noise, color2: [200, 90, 20], scale: 0.004, octaves: 2}
  - name: cup                             # cup-like clutter: a cylinder with a handle, on the table
    type: cylinder
    radius: 0.040
    height: 0.100
    pose: {position: [3.5, 0.45, 0.25]}
    material:
      color: [235, 235, 225]
      texture: {type: noise, color2: [150, 150, 170], scale: 0.01, octaves: 3}
  - name: cup_handle
    type: box
    size: [0.012, 0.020, 0.060]
    mount: cup
    pose: {position: [0, -0.048, 0]}
    target: false
    material: {color: [225, 225, 215]}
  - name: table
    type: plane
    pose: {position: [0, 0, 0.20]}
    material:
      color: [150, 110, 70]
      texture: {type: checker_noise, size: 0.05, color2: [120, 85, 55], scale: 0.008, amount: 0.35}
  - name: wall
    type: plane
    pose: {position: [4.0, 0, 0], pitch_deg: -90}   # normal towards the cameras
    material:
      color: [210, 210, 200]
      texture: {type: noise, color2: [60, 70, 90], scale: 0.02, octaves: 4}

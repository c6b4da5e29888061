# Scenario 1 (share/scenes/static_target.yaml: a 40 mm ball at 10 positions 22.5 mm apart, 0.7 m in
# front of a 100 mm-baseline pair of 12 mm lenses on 3.45 um pixels, 2448 x 2048, cup clutter behind)
# with the two cameras TOED IN: each turned by atan(0.05 / 0.95) = 3.013 deg towards the rig's axis
# (look_at a point 0.95 m ahead), so the optical axes cross 0.95 m in front of the baseline and the
# pair is not rectified (R is a 6.03 deg rotation about the cameras' y axis). Everything else is
# scenario 1's. Its calibration, computed from these poses, is
# pipelines/measurement/verged_calibration.yaml; pipelines/measurement/general-localization.yaml
# localises the ball from this unrectified pair by geometry.triangulate_general.
# No stereo_pairs entry: sim.scene renders disparity for rectified pairs only.
name: static-target-verged
description: scenario 1 with both cameras toed in by 3.01 deg (optical axes crossing 0.95 m ahead)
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
      pose: {position: [0, 0.05, 0], look_at: [0.95, 0, 0]}    # body y is left
    - name: right
      intrinsics: {fx: 3478.26, fy: 3478.26, cx: 1223.5, cy: 1023.5, width: 2448, height: 2048}
      pose: {position: [0, -0.05, 0], look_at: [0.95, 0, 0]}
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
    pose: {position: [1.0, 0.12, 0.25]}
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
    pose: {position: [1.5, 0, 0], pitch_deg: -90}   # normal towards the cameras
    material:
      color: [210, 210, 200]
      texture: {type: noise, color2: [60, 70, 90], scale: 0.02, octaves: 4}

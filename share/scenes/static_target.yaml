# Scenario 1 — static target: a 40 mm ball 700 mm in front of a 100 mm-baseline stereo pair
# (12 mm lens on 3.45 um pixels: f = 12 / 0.00345 = 3478.26 px; 2448 x 2048), at 10 positions
# 22.5 mm apart (one per frame, left to right across the view), with a cup on the table behind it.
# "700 mm in front": along the optical axis, from the pair's baseline to the ball's centre.
name: static-target
description: 40 mm ball at 10 positions 22.5 mm apart, 0.7 m from a 100 mm stereo pair, cup clutter behind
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

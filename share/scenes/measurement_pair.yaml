# A synthetic stereo pair for the measurement pipelines (pipelines/measurement/synthetic-*.yaml):
# one frame, 320 x 240 grey (the measurement paper's size), a rectified pair of baseline 100 mm
# with f = 300 px (horizontal field of view 2 atan(160 / 300) = 56.1 deg), looking at a textured
# box, ball and post standing on a textured floor in front of a textured wall. Exact disparities
# (f B / Z): wall at 4 m 7.5 px, ball 2.2 m about 14 px, box 1.5 m about 21 px, post 1.0 m about
# 31 px, floor 20 px at the bottom row down to the wall's 7.5 px; 48 disparities cover it all.
# Every surface carries value noise of a few centimetres, so a local matcher finds texture
# everywhere; a little image noise (sigma 1 grey level) keeps the pair from being too ideal.
name: measurement-pair
description: 320x240 grey rectified pair (B = 0.1 m, f = 300 px) of a box, ball and post on a floor before a wall
fps: 10
frames: 1
seed: 7
background: [120, 120, 120]
light: {direction: [-0.5, 0.4, 0.77], ambient: 0.45, diffuse: 0.55}
photometric: {noise_sigma: 1.0}
rig:
  cameras:
    - name: left
      intrinsics: {fx: 300, fy: 300, cx: 159.5, cy: 119.5, width: 320, height: 240}
      pose: {position: [0, 0.05, 0]}        # body y is left
      mono: true
    - name: right
      intrinsics: {fx: 300, fy: 300, cx: 159.5, cy: 119.5, width: 320, height: 240}
      pose: {position: [0, -0.05, 0]}
      mono: true
  stereo_pairs:
    - {left: left, right: right}
objects:
  - name: box
    type: box
    size: [0.4, 0.4, 0.4]
    pose: {position: [1.7, 0.35, -0.4], yaw_deg: 25}
    material:
      color: [200, 80, 60]
      texture: {type: noise, color2: [90, 40, 140], scale: 0.02, octaves: 3}
  - name: ball
    type: sphere
    radius: 0.25
    pose: {position: [2.2, -0.45, -0.35]}
    material:
      color: [240, 220, 60]
      texture: {type: noise, color2: [40, 120, 40], scale: 0.025, octaves: 3}
  - name: post
    type: cylinder
    radius: 0.08
    height: 0.9
    pose: {position: [1.0, -0.30, -0.15]}
    material:
      color: [230, 230, 230]
      texture: {type: noise, color2: [60, 60, 80], scale: 0.015, octaves: 3}
  - name: floor
    type: plane
    pose: {position: [0, 0, -0.6]}
    material:
      color: [150, 110, 70]
      texture: {type: checker_noise, size: 0.25, color2: [90, 70, 50], scale: 0.02, amount: 0.5}
  - name: wall
    type: plane
    pose: {position: [4.0, 0, 0], pitch_deg: -90}   # normal towards the cameras
    material:
      color: [210, 210, 200]
      texture: {type: noise, color2: [50, 60, 90], scale: 0.04, octaves: 4}

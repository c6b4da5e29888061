# measurement_hard_pair.yaml with the right camera's gain and bias equal to the left's (1 and 0):
# the same geometry, objects, noise and seed, so the two pairs differ by the exposure alone. The
# geometry and disparities: measurement_hard_pair.yaml (keep the two in step).
name: measurement-hard-pair-same-exposure
description: 560x380 grey rectified pair (B = 0.16 m, f = 480 px, 24..107 px) with large textureless surfaces, both views exposed alike
fps: 10
frames: 1
seed: 11
background: [120, 120, 120]
light: {direction: [-0.5, 0.4, 0.77], ambient: 0.45, diffuse: 0.55}
photometric: {noise_sigma: 1.5}
rig:
  cameras:
    - name: left
      intrinsics: {fx: 480, fy: 480, cx: 279.5, cy: 189.5, width: 560, height: 380}
      pose: {position: [0, 0.08, 0]}        # body y is left
      mono: true
    - name: right
      intrinsics: {fx: 480, fy: 480, cx: 279.5, cy: 189.5, width: 560, height: 380}
      pose: {position: [0, -0.08, 0]}
      mono: true
  stereo_pairs:
    - {left: left, right: right}
objects:
  - name: wall
    type: plane
    pose: {position: [3.2, 0, 0], pitch_deg: -90}   # normal towards the cameras
    material: {color: [182, 178, 170]}
  - name: poster
    type: plane
    extent: [0.5, 0.5]                               # height, width (local x is up after the pitch)
    pose: {position: [3.18, -1.54, 0.8], pitch_deg: -90}
    material:
      color: [200, 190, 150]
      texture: {type: checker_noise, size: 0.1, color2: [60, 70, 110], scale: 0.03, amount: 0.6}
  - name: floor
    type: plane
    pose: {position: [0, 0, -0.8]}
    material:
      color: [150, 110, 70]
      texture: {type: checker_noise, size: 0.3, color2: [90, 70, 50], scale: 0.03, amount: 0.5}
  - name: cabinet
    type: box
    size: [0.5, 1.0, 0.75]
    pose: {position: [1.95, -0.45, -0.425], yaw_deg: 12}
    material: {color: [150, 160, 180]}
  - name: board
    type: plane
    extent: [0.8, 0.8]
    pose: {position: [1.6, 0.62, 0.05], pitch_deg: -90, yaw_deg: 50}
    material:
      color: [210, 200, 160]
      texture: {type: noise, color2: [70, 60, 50], scale: 0.02, octaves: 3}
  - name: pedestal
    type: cylinder
    radius: 0.06
    height: 0.55
    pose: {position: [1.15, 0.10, -0.525]}
    material:
      color: [120, 120, 130]
      texture: {type: noise, color2: [40, 40, 50], scale: 0.015, octaves: 3}
  - name: ball
    type: sphere
    radius: 0.13
    pose: {position: [1.15, 0.10, -0.12]}
    material:
      color: [220, 190, 80]
      texture: {type: noise, color2: [60, 90, 40], scale: 0.02, octaves: 3}
  - name: post
    type: cylinder
    radius: 0.05
    height: 1.6
    pose: {position: [0.77, -0.15, 0]}
    material:
      color: [210, 210, 210]
      texture: {type: noise, color2: [50, 50, 70], scale: 0.012, octaves: 3}

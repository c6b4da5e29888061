# A harder synthetic stereo pair for the measurement pipelines (pipelines/measurement/
# synthetic-hard-*.yaml, issue 20): a stand-in with exact ground truth for the later Middlebury
# generations (2005/2006/2014), which are not in the shared data: a wider disparity range, large
# textureless surfaces and an exposure difference between the views. 560 x 380 grey (720 x 480
# made one stereo.gc run take over 20 s here, too slow for a test).
# Rig: rectified, baseline 160 mm, f = 480 px (horizontal field of view 2 atan(280 / 480) =
# 60.51 deg), so d = f B / Z = 76.8 px m / Z. Exact disparities per surface:
#   wall (plain, solid grey: shading only)       3.2 m   24.0 px; 31 % of the image
#   poster on the wall (textured)                3.18 m  24.2 px
#   floor (textured, slanted by the view)        3.2 .. 2.02 m   24 px (far) .. 38 px (bottom row)
#   cabinet (plain box, yawed 12 deg)            front face 1.81 .. 1.60 m, 42.4 .. 48.0 px (solid:
#                                                a 260 x 170 px textureless face), left face
#                                                (mostly behind the ball) 36.7 .. 48.0 px
#   board (textured plane, slanted 50 deg)       1.91 m (40.2 px) .. 1.32 m (58 px) where the
#                                                image's left edge cuts it
#   ball (textured) on a pedestal (textured)     1.02 .. 1.15 m, 75 px at its front
#   post (textured, nearest)                     0.72 m  106.7 px
# The post hides about 60 px of the cabinet and floor beside it from the right view. 112
# disparities (a multiple of 16 for SGBM) cover 0..111 px.
# Exposure: the right camera has gain 1.2 and bias -8 grey levels (the left 1 and 0), as a pair
# taken with different exposures; measurement_hard_pair_same_exposure.yaml is this scene with the
# right camera's gain and bias equal to the left's (keep the two in step). Image noise sigma 1.5
# grey levels: on the plain surfaces it is the only signal a matcher sees.
# Not modelled: imperfect rectification (sim.scene's stereo pairs are exactly rectified) and
# non-Lambertian lighting differences.
name: measurement-hard-pair
description: 560x380 grey rectified pair (B = 0.16 m, f = 480 px, 24..107 px) with large textureless surfaces and a right view exposed 1.2x - 8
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
      gain: 1.2
      bias: -8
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

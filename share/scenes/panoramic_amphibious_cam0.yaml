# panoramic_amphibious.yaml's camera 0 alone (the held-back frames of the amphibious targets for the
# detector comparison, pipelines/panoramic/detector-net.yaml and detector-test-data.yaml): the same
# pixels as the run's pair0_left, land -> water -> land (the camera under water in frames 36-124),
# eight times faster to render; target 0 in front of the camera in every frame (160 boxes: the
# neighbours' targets stay out of its view). The training positions
# (panoramic_amphibious_train*.yaml) are drawn with other seeds.
name: panoramic-amphibious-cam0
description: camera 0 of the panoramic rig floating, diving to 0.9 m and surfacing, four target robots around it
fps: 10
frames: 160
seed: 3
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
photometric:
  underwater: {attenuation: [0.30, 0.08, 0.06], water_color: [20, 85, 105]}
water:
  surface_z: 0
  underwater_look: below_surface
  flat_port_refraction: true
  refractive_index: 1.333
  pressure: {rate_hz: 25, noise_pa: 100}
rig:                               # camera 0 (pair0_left) of ../rigs/panoramic.yaml alone
  cameras:
    - name: pair0_left
      intrinsics: {fx: 200, fy: 200, cx: 428.5, cy: 199.5, width: 858, height: 400}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
  trajectory:
    type: waypoints
    points:
      - {t: 0, position: [0, 0, 0.30]}
      - {t: 3, position: [0, 0, 0.30]}
      - {t: 5, position: [0, 0, -0.90]}
      - {t: 11, position: [0, 0, -0.90]}
      - {t: 13, position: [0, 0, 0.30]}
      - {t: 16, position: [0, 0, 0.30]}
objects:
  - name: target0
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 11, min: [1.25, -0.25, -0.15], max: [1.75, 0.25, -0.15], hold_frames: 5, yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target1
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 12, min: [-0.25, 1.25, -0.15], max: [0.25, 1.75, -0.15], hold_frames: 5, yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target2
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 13, min: [-1.75, -0.25, -0.15], max: [-1.25, 0.25, -0.15], hold_frames: 5, yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target3
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 14, min: [-0.25, -1.75, -0.15], max: [0.25, -1.25, -0.15], hold_frames: 5, yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: floor
    type: plane
    pose: {position: [0, 0, -1.6]}
    material:
      color: [160, 150, 135]
      texture: {type: checker_noise, size: 0.25, color2: [110, 105, 95], scale: 0.03, amount: 0.4}
  - name: wall_front
    type: plane
    pose: {position: [4, 0, 0], pitch_deg: -90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}
  - name: wall_back
    type: plane
    pose: {position: [-4, 0, 0], pitch_deg: 90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}
  - name: wall_left
    type: plane
    pose: {position: [0, 4, 0], roll_deg: 90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}
  - name: wall_right
    type: plane
    pose: {position: [0, -4, 0], roll_deg: -90}
    material:
      color: [200, 195, 185]
      texture: {type: noise, color2: [70, 75, 95], scale: 0.08, octaves: 4}

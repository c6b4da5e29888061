# The panoramic (amphibious spherical) robot floating with its cameras above the water, diving,
# and surfacing again: land -> water -> land for pipelines/panoramic/land_underwater.yaml. Four
# 300 mm target robots swim with it, one in front of each pair (mounted on the body: each at a new
# random place in a 0.5 m square 1.25-1.75 m in front of its pair every 5 frames, 0.15 m below the
# rig's centre).
#   0-3 s    the body at z = +0.30 m, the cameras in air (the surface is z = 0)
#   3-5 s    diving to z = -0.90 m (the cameras go under at 3.5 s)
#   5-11 s   under water (0.9 m: 1.10 bar)
#   11-13 s  surfacing (the cameras come out at 12.5 s)
#   13-16 s  in air again
# Under water each camera sees through its flat port (water.flat_port_refraction: the rays bend,
# share/rigs/panoramic_pair_underwater.yaml holds that camera model) and the water's attenuation
# (photometric.underwater, below the surface only). The body's pressure sensor reads at 25 Hz with
# 100 Pa (1 mbar) of noise: its own stream (scene.pressure), not the cameras' 10 Hz.
name: panoramic-amphibious
description: the panoramic rig floating, diving to 0.9 m and surfacing, four target robots around it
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
rig:
  file: ../rigs/panoramic.yaml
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

# Training variant of panoramic_amphibious.yaml in the air (the detector network's training frames,
# pipelines/panoramic/detector-training-data.yaml): the left camera of each pair, the rig floating
# with its cameras 0.30 m above the water as in the amphibious run's first and last 3 s, the same
# grey target spheres (no marks), water, floor 1.6 m down and walls; the four targets (mounted on the
# body, 0.15 m below its centre) at 40 random positions and yaws each, one in front of each pair in a
# box 0.8-2.6 m out and +-1.2 m across (wider and nearer/farther than the run's 0.5 m square at
# 1.5 m), drawn with seeds 31-34 (the run's are 11-14). The underwater look:
# panoramic_amphibious_train_underwater.yaml.
name: panoramic-amphibious-train
description: panoramic rig above the water; four grey target spheres at 40 random training positions each
fps: 10
frames: 40
seed: 32
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
photometric:
  underwater: {attenuation: [0.30, 0.08, 0.06], water_color: [20, 85, 105]}
water:                             # panoramic_amphibious.yaml's water (no pressure stream)
  surface_z: 0
  underwater_look: below_surface
  flat_port_refraction: true
  refractive_index: 1.333
rig:                               # the left camera of each pair of ../rigs/panoramic.yaml
  pose: {position: [0, 0, 0.30]}  # the body in the world: cameras in the air
  cameras:
    - name: pair0_left
      intrinsics: &panoramic {fx: 200, fy: 200, cx: 428.5, cy: 199.5, width: 858, height: 400}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
    - name: pair1_left
      intrinsics: *panoramic
      pose: {position: [-0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair2_left
      intrinsics: *panoramic
      pose: {position: [-0.100000, -0.050000, 0], yaw_deg: 180}
    - name: pair3_left
      intrinsics: *panoramic
      pose: {position: [0.050000, -0.100000, 0], yaw_deg: 270}
objects:
  - name: target0                  # in front of pair 0: 0.8-2.6 m out, +-1.2 m across
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 31, min: [0.8, -1.2, -0.15], max: [2.6, 1.2, -0.15], yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target1                  # in front of pair 1: 0.8-2.6 m out, +-1.2 m across
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 32, min: [-1.2, 0.8, -0.15], max: [1.2, 2.6, -0.15], yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target2                  # in front of pair 2: 0.8-2.6 m out, +-1.2 m across
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 33, min: [-2.6, -1.2, -0.15], max: [-0.8, 1.2, -0.15], yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target3                  # in front of pair 3: 0.8-2.6 m out, +-1.2 m across
    type: sphere
    radius: 0.15
    mount: body
    trajectory: {type: random, seed: 34, min: [-1.2, -2.6, -0.15], max: [1.2, -0.8, -0.15], yaw_deg: [-180, 180]}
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

# Training variant of panoramic_formation.yaml (pipelines/panoramic/detector-training-data.yaml): the
# left camera of each pair, the rig 0.30 m above the floor, the formation's two robot looks (grey
# spheres without marks: robot 0's on targets 0 and 2, robot 1's bluer one on targets 1 and 3), one
# in front of each pair at 40 random positions and yaws in a box 0.8-2.6 m out and +-1.2 m across,
# drawn with seeds 51-54 (the formation run's robots move on fixed waypoints). On land: the
# formation runs in the air only.
name: panoramic-formation-train
description: panoramic rig; the formation's two target looks at 40 random training positions around it
fps: 10
frames: 40
seed: 52
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:                               # the left camera of each pair of ../rigs/panoramic.yaml
  pose: {position: [0, 0, 0.30]}  # the body in the world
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
    trajectory: {type: random, seed: 51, min: [0.8, -1.2, 0.15], max: [2.6, 1.2, 0.15], yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target1                  # in front of pair 1: 0.8-2.6 m out, +-1.2 m across
    type: sphere
    radius: 0.15
    trajectory: {type: random, seed: 52, min: [-1.2, 0.8, 0.15], max: [1.2, 2.6, 0.15], yaw_deg: [-180, 180]}
    material:
      color: [225, 230, 235]
      texture: {type: noise, color2: [160, 165, 180], scale: 0.035, octaves: 3}
  - name: target2                  # in front of pair 2: 0.8-2.6 m out, +-1.2 m across
    type: sphere
    radius: 0.15
    trajectory: {type: random, seed: 53, min: [-2.6, -1.2, 0.15], max: [-0.8, 1.2, 0.15], yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: target3                  # in front of pair 3: 0.8-2.6 m out, +-1.2 m across
    type: sphere
    radius: 0.15
    trajectory: {type: random, seed: 54, min: [-1.2, -2.6, 0.15], max: [1.2, -0.8, 0.15], yaw_deg: [-180, 180]}
    material:
      color: [225, 230, 235]
      texture: {type: noise, color2: [160, 165, 180], scale: 0.035, octaves: 3}
  - name: floor
    type: plane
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

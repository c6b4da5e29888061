# panoramic_robot_train.yaml under water: the same four cameras and objects, the cooperative scenes' water
# (attenuation [0.45, 0.12, 0.08] /m, water colour [15, 80, 100]) and noise sigma 2 grey levels; the
# robot at 80 other random positions and yaws (seeds 21-24), 20 in front of each pair.
name: panoramic-robot-train-underwater
description: panoramic rig under water; the target robot at 80 random training positions around it
fps: 10
frames: 80
seed: 22
background: [180, 190, 205]
photometric:
  underwater: {attenuation: [0.45, 0.12, 0.08], water_color: [15, 80, 100]}
  noise_sigma: 2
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
  - name: target_robot
    type: sphere
    radius: 0.15
    trajectory:
      type: sequence
      segments:
        - frames: 20                      # in front of pair 0: 0.8-2.6 m out, +-1.2 m across
          trajectory: {type: random, seed: 21, min: [0.8, -1.2, 0.15], max: [2.6, 1.2, 0.15], yaw_deg: [-180, 180]}
        - frames: 20                      # in front of pair 1: 0.8-2.6 m out, +-1.2 m across
          trajectory: {type: random, seed: 22, min: [-1.2, 0.8, 0.15], max: [1.2, 2.6, 0.15], yaw_deg: [-180, 180]}
        - frames: 20                      # in front of pair 2: 0.8-2.6 m out, +-1.2 m across
          trajectory: {type: random, seed: 23, min: [-2.6, -1.2, 0.15], max: [-0.8, 1.2, 0.15], yaw_deg: [-180, 180]}
        - frames: 20                      # in front of pair 3: 0.8-2.6 m out, +-1.2 m across
          trajectory: {type: random, seed: 24, min: [-1.2, -2.6, 0.15], max: [1.2, -0.8, 0.15], yaw_deg: [-180, 180]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
      marks:
        - {direction: [1, 0, 0], angle_deg: 25, color: [220, 30, 30]}
        - {direction: [-1, 0, 0], angle_deg: 25, color: [30, 60, 220]}
        - {direction: [0, 0, 1], angle_deg: 20, color: [30, 180, 60]}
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

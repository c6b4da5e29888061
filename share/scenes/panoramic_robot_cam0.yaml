# panoramic_robot.yaml seen by camera 0 (pair 0, left) alone: the same objects and trajectory
# (robot positions drawn with seeds 1-4, then circling twice), so image.0 and boxes.0 are those of
# panoramic_robot.yaml (the renderer draws each camera on its own), rendered eight times faster.
# The held-back land frames of the detector comparison (pipelines/panoramic/detector-net.yaml).
name: panoramic-robot-cam0
description: camera 0 of the panoramic rig; a 300 mm target robot at random positions per pair, then circling twice
fps: 10
frames: 160
seed: 2
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:                               # camera 0 (pair0_left) of ../rigs/panoramic.yaml alone
  pose: {position: [0, 0, 0.30]}  # the body in the world
  cameras:
    - name: pair0_left
      intrinsics: {fx: 200, fy: 200, cx: 428.5, cy: 199.5, width: 858, height: 400}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
objects:
  - name: target_robot
    type: sphere
    radius: 0.15
    trajectory:
      type: sequence
      segments:
        - frames: 20                      # pair 0: 0.5 m square centred 1.5 m in front
          trajectory: {type: random, seed: 1, min: [1.25, -0.25, 0.15], max: [1.75, 0.25, 0.15], yaw_deg: [-180, 180]}
        - frames: 20                      # pair 1: 0.5 m square centred 1.5 m in front
          trajectory: {type: random, seed: 2, min: [-0.25, 1.25, 0.15], max: [0.25, 1.75, 0.15], yaw_deg: [-180, 180]}
        - frames: 20                      # pair 2: 0.5 m square centred 1.5 m in front
          trajectory: {type: random, seed: 3, min: [-1.75, -0.25, 0.15], max: [-1.25, 0.25, 0.15], yaw_deg: [-180, 180]}
        - frames: 20                      # pair 3: 0.5 m square centred 1.5 m in front
          trajectory: {type: random, seed: 4, min: [-0.25, -1.75, 0.15], max: [0.25, -1.25, 0.15], yaw_deg: [-180, 180]}
        - frames: 80                      # then twice around the rig
          trajectory: {type: circle, center: [0, 0, 0.15], radius: 1.5, turns: 2, facing: tangent}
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

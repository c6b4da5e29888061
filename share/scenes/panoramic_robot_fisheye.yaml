# Scenario 2 with real wide-angle lenses: share/scenes/panoramic_robot.yaml (the same target, walls,
# floor, light, seeds and trajectories, frame for frame), but the rig is
# share/rigs/panoramic_fisheye.yaml: every camera an equidistant fisheye with 130 deg across
# (858 x 400 px, f = 377.46 px, the TUM VI lens's k1..k4) instead of a distortion-free pinhole.
# The target's 20 random positions per pair (frames 0-79) and the circling (frames 80-159) are
# those of panoramic_robot.yaml. Its stereo pairs give no disparity truth (a fisheye pair is not
# row-aligned before rectification). Used by pipelines/panoramic/positions-fisheye.yaml.
name: panoramic-robot-fisheye
description: eight-camera panoramic rig with 130 deg fisheye lenses; a 300 mm target robot at random positions per pair, then circling twice
fps: 10
frames: 160
seed: 2
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:
  file: ../rigs/panoramic_fisheye.yaml   # cameras (equidistant fisheyes) and stereo pairs
  pose: {position: [0, 0, 0.30]}  # the body in the world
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

# Scenario 2 — panoramic robot: an eight-camera rig at the origin (four rectified pairs at 90 deg,
# each camera 130 deg x 90 deg: 858 x 400 px, f = 200 px, so 2 atan(429 / 200) = 130.0 deg and
# 2 atan(200 / 200) = 90 deg). A target robot (300 mm sphere) takes 20 random positions in a 0.5 m
# square (horizontal, on the floor) centred 1.5 m in front of each pair — frames 0-79, pair by pair —
# then circles the rig twice at 1.5 m (frames 80-159).
# The rig (share/rigs/panoramic.yaml): pair k faces yaw 90k deg; each camera sits 10 cm out from the
# centre, the two of a pair 10 cm apart.
name: panoramic-robot
description: eight-camera panoramic rig; a 300 mm target robot at random positions per pair, then circling twice
fps: 10
frames: 160
seed: 2
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:
  file: ../rigs/panoramic.yaml     # cameras and stereo pairs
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

# The panoramic robot in a formation (the panoramic paper's use of the rig: the robot keeping its
# place among others): two 300 mm target robots, one in front of pair I and one in front of pair II,
# moving for 4 s so that their distance changes (1.87 m at the start, 2.53 m at the end). Each is
# seen by one pair only: robot 0 stays within 12 deg of pair I's axis, robot 1 within 12 deg of
# pair II's, and each pair's field reaches 65 deg from its axis, so neither robot enters the
# other's pair. pipelines/panoramic/formation.yaml measures where robot 1 is from robot 0.
name: panoramic-formation
description: eight-camera panoramic rig; two target robots in front of pairs I and II, moving apart
fps: 10
frames: 40
seed: 5
background: [180, 190, 205]
light: {direction: [0.3, -0.2, 0.93], ambient: 0.4, diffuse: 0.6}
rig:
  file: ../rigs/panoramic.yaml
  pose: {position: [0, 0, 0.30]}
objects:
  - name: robot0
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [{position: [1.30, -0.25, 0.15], t: 0}, {position: [1.70, 0.20, 0.15], t: 3.9}]}
    material:
      color: [235, 235, 240]
      texture: {type: noise, color2: [170, 170, 185], scale: 0.03, octaves: 3}
  - name: robot1
    type: sphere
    radius: 0.15
    trajectory: {type: waypoints, points: [{position: [0.25, 1.30, 0.15], t: 0}, {position: [-0.30, 1.75, 0.15], t: 3.9}]}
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

# Two cooperative robots (the RGB-D + IMU cooperative localisation paper, section 5.1): robot 1 (the
# master) fixed at the origin, robot 2 (the slave) at 30 positions ahead of it, one per frame (the
# paper's 30 groups). Both are 350 mm spheres 0.6 m deep in a pool. Robot 1 carries an RGB-D camera
# (share/rigs/cooperative_rgbd.yaml): the colour camera rgb1 and the depth camera depth1 25 mm to
# its right, slightly turned, so registration has a real R and T.
# depth.k of depth1 is exact; depth.sensor_model adds the sensor's errors. Robot 1 is not a target:
# the truth (positions_body, boxes) is robot 2 only (object index 1).
name: cooperative-two-robots
description: master robot with an RGB-D camera (colour + separate depth camera), slave at 30 positions ahead
fps: 10
frames: 30
seed: 5
light: {direction: [0.1, 0.2, 0.97], ambient: 0.45, diffuse: 0.55}
photometric:
  underwater: {attenuation: [0.45, 0.12, 0.08], water_color: [15, 80, 100]}
water: {surface_z: 1.2, density: 1000}
rig:
  file: ../rigs/cooperative_rgbd.yaml   # rgb1 (colour) and depth1 (depth), 25 mm apart
  pose: {position: [0, 0, 0.6]}
objects:
  - name: robot1
    type: sphere
    radius: 0.175
    mount: body
    target: false
    material: &shell
      color: [240, 240, 235]
      texture: {type: noise, color2: [180, 180, 190], scale: 0.04, octaves: 2}
      marks:
        - {direction: [1, 0, 0], angle_deg: 20, color: [220, 30, 30]}
        - {direction: [0, 1, 0], angle_deg: 20, color: [30, 180, 60]}
        - {direction: [0, -1, 0], angle_deg: 20, color: [30, 60, 220]}
        - {direction: [0, 0, 1], angle_deg: 25, color: [240, 220, 30]}
  - name: robot2
    type: sphere
    radius: 0.175
    material: *shell
    trajectory:
      type: waypoints
      points:
      - [0.6500, 0.0000, 0.6000]
      - [0.6672, 0.0219, 0.6081]
      - [0.6845, 0.0382, 0.6149]
      - [0.7017, 0.0410, 0.6190]
      - [0.7190, 0.0271, 0.6199]
      - [0.7362, 0.0000, 0.6173]
      - [0.7534, -0.0306, 0.6118]
      - [0.7707, -0.0523, 0.6042]
      - [0.7879, -0.0551, 0.5958]
      - [0.8052, -0.0358, 0.5882]
      - [0.8224, -0.0000, 0.5827]
      - [0.8397, 0.0393, 0.5801]
      - [0.8569, 0.0663, 0.5810]
      - [0.8741, 0.0692, 0.5851]
      - [0.8914, 0.0445, 0.5919]
      - [0.9086, 0.0000, 0.6000]
      - [0.9259, -0.0479, 0.6081]
      - [0.9431, -0.0804, 0.6149]
      - [0.9603, -0.0832, 0.6190]
      - [0.9776, -0.0532, 0.6199]
      - [0.9948, -0.0000, 0.6173]
      - [1.0121, 0.0566, 0.6118]
      - [1.0293, 0.0944, 0.6042]
      - [1.0466, 0.0973, 0.5958]
      - [1.0638, 0.0618, 0.5882]
      - [1.0810, 0.0000, 0.5827]
      - [1.0983, -0.0653, 0.5801]
      - [1.1155, -0.1085, 0.5810]
      - [1.1328, -0.1113, 0.5851]
      - [1.1500, -0.0705, 0.5919]
  - name: pool_floor
    type: plane
    material:
      color: [200, 225, 235]
      texture: {type: checker_noise, size: 0.2, color2: [60, 120, 190], scale: 0.02, amount: 0.25}
  - name: pool_wall_front
    type: plane
    pose: {position: [3, 0, 0], pitch_deg: -90}
    material: &pool_wall
      color: [180, 215, 230]
      texture: {type: checker_noise, size: 0.2, color2: [90, 150, 200], scale: 0.02, amount: 0.3}
  - name: pool_wall_left
    type: plane
    pose: {position: [0, 3, 0], roll_deg: 90}
    material: *pool_wall
  - name: pool_wall_right
    type: plane
    pose: {position: [0, -3, 0], roll_deg: -90}
    material: *pool_wall

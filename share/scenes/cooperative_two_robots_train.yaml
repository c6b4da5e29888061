# The training variant of cooperative_two_robots.yaml, for the robot detector of the two-robot
# pipelines (pipelines/cooperative/train-two-robots-{hog,hogcn}.yaml): the same pool, light,
# underwater photometric, rig and robots, but robot 2 at 60 positions drawn uniformly (random
# trajectory, seed 101) from a box a little larger than the test positions' (x 0.60-1.25 m, y
# +-0.15 m, z 0.55-0.65 m, versus the test's 0.65-1.15, -0.11..0.10, 0.58-0.62) and turned by a
# random yaw (the test robot is never turned), so no training frame is a test frame: the robot is
# rendered at other places (the nearest training position is 20.4 mm from the nearest test one,
# measured with io.positions_writer on both scenes) and shows other sides of its caps. Everything but
# robot 2's trajectory, the frame count, the seed (6: other noise) and the name is copied from the
# test scene; keep the two alike when either changes.
name: cooperative-two-robots-train
description: training variant of cooperative-two-robots, robot 2 at 60 random positions and yaws
fps: 10
frames: 60
seed: 6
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
    trajectory: {type: random, seed: 101, min: [0.60, -0.15, 0.55], max: [1.25, 0.15, 0.65], yaw_deg: [-180, 180]}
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

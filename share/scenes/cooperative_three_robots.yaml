# Three cooperative robots (the RGB-D + IMU cooperative localisation paper, section 5.2, Figs. 12-14):
# robot 1 (the master) fixed at the world origin, facing +x; robot 2 0.8 m ahead of it, first facing
# robot 1 (yaw 180 deg: robot 1 on its x axis), then turning in place to yaw 90 deg, where robot 3
# (0.8 m to robot 2's left) comes onto its x axis; robot 3 fixed. The paper's robot 2 turns from
# 31 to 138 deg; ours turns by 90 deg, so that robot 3 stays out of robot 1's view (robot 3 is only
# reachable through the chain robot 1 -> robot 2 -> robot 3). 350 mm spheres 0.6 m deep in a pool,
# 0.6 m above its floor; the world frame is robot 1's body frame (the paper's F^W).
# Every robot carries the same RGB-D camera (share/rigs/cooperative_rgbd.yaml) and an IMU at 100 Hz
# with white noise and a gyro bias (robot 2's yaw drifts by it while it turns).
# A pipeline renders it once per observing robot: sim.scene with body_object: robot1 / robot2 and
# frame_prefix: r1/ / r2/ (pipelines/cooperative/three-robots.yaml); each robot's own sphere is
# then its body, not a target. Object indices (the ids of boxes and positions): robot1 0, robot2 1,
# robot3 2.
# Timeline (10 frames/s, 60 frames): 0-2 s robot 2 at rest facing robot 1 (the IMU filters
# initialise), 2-4 s it turns (-45 deg/s), 4-6 s at rest facing robot 3.
name: cooperative-three-robots
description: master at the origin, robot 2 turning from robot 1 to robot 3, robot 3 beside it; RGB-D and IMU on each robot
fps: 10
frames: 60
seed: 7
light: {direction: [0.1, 0.2, 0.97], ambient: 0.45, diffuse: 0.55}
photometric:
  underwater: {attenuation: [0.45, 0.12, 0.08], water_color: [15, 80, 100]}
water: {surface_z: 0.6, density: 1000}
imu: {rate_hz: 100, gyro_noise: 0.002, accel_noise: 0.02, gyro_bias: [0, 0, 0.001]}
rig:
  file: ../rigs/cooperative_rgbd.yaml   # rgb1 (colour) and depth1 (depth), 25 mm apart, on each robot
objects:
  - name: robot1
    type: sphere
    radius: 0.175
    pose: {position: [0, 0, 0]}   # the world frame is robot 1's (the paper's F^W)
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
        - {position: [0.8, 0, 0], yaw_deg: 180, t: 0}
        - {position: [0.8, 0, 0], yaw_deg: 180, t: 2}
        - {position: [0.8, 0, 0], yaw_deg: 90, t: 4}
        - {position: [0.8, 0, 0], yaw_deg: 90, t: 6}
  - name: robot3
    type: sphere
    radius: 0.175
    pose: {position: [0.8, 0.8, 0], yaw_deg: -90}
    material: *shell
  - name: pool_floor
    type: plane
    pose: {position: [0, 0, -0.6]}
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
  - name: pool_wall_back
    type: plane
    pose: {position: [-3, 0, 0], pitch_deg: 90}
    material: *pool_wall

# Scenario 3 — cooperative robots: three spherical robots (350 mm shells) in a pool, each with an
# RGB-D-like camera (colour image + depth map, 640 x 480, f = 525 px) on its shell looking out.
# The middle robot ("b", the rig body) yaws from 31 deg to 138 deg over 25 s with a small roll/pitch
# wobble; its IMU and pressure (depth below the surface) are the rig's outputs.
#
# Triangle. The issue asks for an obtuse triangle "30 cm, 30 cm, 50 cm apart". As centre-to-centre
# distances 350 mm spheres 300 mm apart would interpenetrate, so the distances are taken as gaps
# between the shells: centre distances 0.65 m (a-b), 0.65 m (b-c) and 0.85 m (a-c). That triangle is
# acute (81.6 deg at b); an obtuse one with these gaps does not exist. Robot b at the origin, a and c
# ahead of it: a = (sqrt(0.65^2 - 0.425^2), +0.425) = (0.4918079, 0.425), c the mirror image, all 0.6 m deep.
name: cooperative-robots
description: three 350 mm spherical robots in a pool; the middle one yaws 31 -> 138 deg over 25 s; RGB-D camera on each
fps: 10
frames: 251
seed: 3
light: {direction: [0.1, 0.2, 0.97], ambient: 0.45, diffuse: 0.55}
photometric:
  underwater: {attenuation: [0.45, 0.12, 0.08], water_color: [15, 80, 100]}
water: {surface_z: 1.2, density: 1000}
rig:
  trajectory:
    type: waypoints
    points:
      - {t: 0, position: [0, 0, 0.6], yaw_deg: 31}
      - {t: 25, position: [0, 0, 0.6], yaw_deg: 138}
    wobble: {roll_deg: 3, pitch_deg: 2, period_s: 4}
  cameras:
    - name: rgbd_b
      mount: b
      intrinsics: &rgbd {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [0.19, 0, 0]}      # 15 mm outside the shell, looking along the robot's +x
    - name: rgbd_a
      mount: a
      intrinsics: *rgbd
      pose: {position: [0.19, 0, 0]}
    - name: rgbd_c
      mount: c
      intrinsics: *rgbd
      pose: {position: [0.19, 0, 0]}
objects:
  - name: b
    type: sphere
    radius: 0.175
    mount: body
    material: &shell
      color: [240, 240, 235]
      texture: {type: noise, color2: [180, 180, 190], scale: 0.04, octaves: 2}
      marks:
        - {direction: [1, 0, 0], angle_deg: 20, color: [220, 30, 30]}
        - {direction: [0, 1, 0], angle_deg: 20, color: [30, 180, 60]}
        - {direction: [0, -1, 0], angle_deg: 20, color: [30, 60, 220]}
        - {direction: [0, 0, 1], angle_deg: 25, color: [240, 220, 30]}
  - name: a
    type: sphere
    radius: 0.175
    pose: {position: [0.4918079, 0.425, 0.6], yaw_deg: -139.168}   # faces b
    material: *shell
  - name: c
    type: sphere
    radius: 0.175
    pose: {position: [0.4918079, -0.425, 0.6], yaw_deg: 139.168}   # faces b
    material: *shell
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
  - name: pool_wall_back
    type: plane
    pose: {position: [-3, 0, 0], pitch_deg: 90}
    material: *pool_wall
  - name: pool_wall_left
    type: plane
    pose: {position: [0, 3, 0], roll_deg: 90}
    material: *pool_wall
  - name: pool_wall_right
    type: plane
    pose: {position: [0, -3, 0], roll_deg: -90}
    material: *pool_wall

# A moving stereo rig with an IMU, for the trajectory and attitude pipelines
# (pipelines/sim/trajectory-imu.yaml): the rig circles a textured post at 1.2 m radius, once per
# 20 s, facing the centre, and wobbles in roll, pitch and yaw (+-8, +-6, +-4 deg, period 2.5 s), so
# roll and pitch change by up to 20 deg/s. The IMU at the body origin feels gravity plus the
# centripetal r w^2 = 0.118 m/s^2 (the wobble turns the body about that origin, so it adds no
# force): an accelerometer-levelled attitude is off by up to atan(0.118 / 9.807) = 0.69 deg. Cameras: a rectified 160 x 120 grey pair, B = 0.1 m,
# 20 Hz; IMU: 200 Hz at the body origin, exact (no noise, no bias) unless a variant adds them.
# 4 s, 80 frames, 800 IMU samples.
name: trajectory-imu
description: stereo pair (20 Hz) and IMU (200 Hz) circling a post with a roll/pitch/yaw wobble
fps: 20
frames: 80
seed: 11
background: [110, 120, 130]
light: {direction: [-0.4, 0.3, 0.86], ambient: 0.45, diffuse: 0.55}
imu: {rate_hz: 200}
rig:
  trajectory:
    type: circle
    center: [0, 0, 0]
    radius: 1.2
    period_s: 20
    facing: center
    wobble: {roll_deg: 8, pitch_deg: 6, yaw_deg: 4, period_s: 2.5}
  cameras:
    - name: left
      intrinsics: {fx: 150, fy: 150, cx: 79.5, cy: 59.5, width: 160, height: 120}
      pose: {position: [0, 0.05, 0]}
      mono: true
    - name: right
      intrinsics: {fx: 150, fy: 150, cx: 79.5, cy: 59.5, width: 160, height: 120}
      pose: {position: [0, -0.05, 0]}
      mono: true
  stereo_pairs:
    - {left: left, right: right}
objects:
  - name: post
    type: cylinder
    radius: 0.15
    height: 1.2
    pose: {position: [0, 0, 0]}
    material:
      color: [220, 200, 180]
      texture: {type: noise, color2: [60, 60, 90], scale: 0.02, octaves: 3}
  - name: floor
    type: plane
    pose: {position: [0, 0, -0.8]}
    material:
      color: [150, 110, 70]
      texture: {type: checker_noise, size: 0.25, color2: [90, 70, 50], scale: 0.02, amount: 0.5}

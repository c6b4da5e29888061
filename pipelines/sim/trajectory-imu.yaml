# The IMU attitude filter on the synthetic rig of share/scenes/trajectory_imu.yaml (20 Hz stereo,
# 200 Hz exact IMU, circling and wobbling), scored against the scene's exact body pose: the ten IMU
# samples between two images reach imu.attitude as one batch (policy between), one attitude per left
# image; eval.trajectory compares its orientation with the true one (tilt = roll/pitch error,
# rotation ATE, rotation RPE between frames). The attitude carries no position, so the metres
# figures of eval.trajectory are the rig's distance from the origin here, not an error.
# Result (tests/plugins/sim/pipeline_test.cpp explains each): tilt 0.692 deg max (the circle's
# centripetal acceleration read as gravity), rotation error 3.55 deg (the same tilt plus the
# wobble's -3.49 deg of yaw at t = 0 that the filter cannot see), rotation RPE 0.008 deg rms.
#
# Run: visionpipe run pipelines/sim/trajectory-imu.yaml --output out/trajectory-imu
name: sim-trajectory-imu
description: imu.attitude on a moving synthetic rig, scored by eval.trajectory against the exact pose
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/trajectory_imu.yaml}
  - id: attitude
    stage: imu.attitude
    params: {init_samples: 1, time_constant_s: 1, initial_yaw_deg: 180}  # the rig starts facing the centre (-x)
    inputs:
      imu: {from: scene.imu, policy: between}
      at: scene.image.0
  - id: attitude_error
    stage: eval.trajectory
    params: {alignment: none, output_path: attitude_errors.csv}
    inputs:
      estimate: attitude.orientation
      truth: scene.rig_pose

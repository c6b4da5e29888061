# EuRoC V1_01 (the shared micro set: 95 stereo pairs 752x480 at 20 Hz, IMU at 200 Hz) through a
# timed pipeline: cam0 + cam1 + IMU from the EuRoC folder, each stream at its own timestamps;
# the pair rectified with the calibration read from the recording's own sensor.yaml files; SGBM
# disparity; the ten IMU samples between two images delivered to imu.attitude as one batch (policy
# between) for one attitude per image; the attitude's tilt scored against OpenVINS' vicon2gt ground
# truth (20 Hz, interpolated by the executor to each image's timestamp).
#
#   euroc ─┬─ left/right ── rectify ── disparity (SGBM)
#          ├─ imu ══ between ══ attitude ── attitude_error ── attitude_errors.csv
#          └─ left ─── (trigger) ──┘            │
#   truth (io.pose_csv, ASL) ═══ interpolate ═══┘
#
# The rig barely moves over these 4.7 s, so the figures are about formats, rates and matching:
# metrics.json shows attitude.imu_matched_count 95 / imu_unmatched_count 0 (every image found its
# IMU samples) and attitude_error's tilt (roll/pitch) error; yaw is unobservable from an IMU alone,
# so rotation figures include the filter's arbitrary initial yaw.
#
# Run: visionpipe run pipelines/euroc/stereo-imu.yaml --output out/euroc
name: euroc-stereo-imu
description: >
  EuRoC V1_01 micro: cam0/cam1 rectified from the recording's sensor files, SGBM disparity, IMU
  attitude from the samples between images (policy between), tilt scored against vicon2gt truth.
nodes:
  - id: euroc
    stage: io.euroc
    params: {folder: "${data}/euroc-v1_01-micro"}

  - id: rectify
    stage: stereo.rectify
    params: {calibration: "${data}/euroc-v1_01-micro", alpha: 0}
    inputs: {left: euroc.left, right: euroc.right}

  # 64 disparities: the 0.11 m baseline and ~458 px focal length reach down to 0.8 m.
  - id: disparity
    stage: stereo.sgbm
    params: {num_disparities: 64, block_size: 5, p1: 200, p2: 800}
    inputs: {left: rectify.left, right: rectify.right}

  - id: attitude
    stage: imu.attitude
    inputs:
      imu: {from: euroc.imu, policy: between}
      at: euroc.left

  - id: truth
    stage: io.pose_csv
    params:
      file: ${data}/euroc-v1_01-micro/gt_openvins/V1_01_easy.csv
      format: asl

  - id: attitude_error
    stage: eval.trajectory
    params: {alignment: none, output_path: attitude_errors.csv}
    inputs:
      estimate: attitude.orientation
      # vicon2gt truth is at 20 Hz: both neighbours of an image lie within 50 ms.
      truth: {from: truth.pose, policy: interpolate, tolerance_ms: 60}

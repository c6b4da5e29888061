# The panoramic robot's eight-camera rig (Scenario 2 of the panoramic paper, synthetic): four
# stereo pairs at 90 deg, each camera 130 deg x 90 deg (858 x 400 px, f = 200 px, so
# 2 atan(429 / 200) = 130.0 deg and 2 atan(200 / 200) = 90 deg), no distortion. Poses are of each
# camera's view frame (x forward, y left, z up) in the body frame (x forward, y left, z up); pair k
# faces yaw 90k deg, each camera 10 cm out from the centre, the two of a pair 10 cm apart:
# position = 0.1 * forward +- 0.05 * left, with forward = (cos yaw, sin yaw, 0).
# Every pair's calibration: panoramic_pair.yaml (the four are alike). Used by
# share/scenes/panoramic_robot.yaml, the panoramic test scenes (rig: {file: ...}) and
# pipelines/panoramic/pairs.yaml (for_each: {rig: ...}).
name: panoramic-rig
description: eight cameras in four parallel stereo pairs at 90 deg, baseline 0.1 m
rig:
  cameras:
    - name: pair0_left
      intrinsics: &panoramic {fx: 200, fy: 200, cx: 428.5, cy: 199.5, width: 858, height: 400}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
    - name: pair0_right
      intrinsics: *panoramic
      pose: {position: [0.100000, -0.050000, 0], yaw_deg: 0}
    - name: pair1_left
      intrinsics: *panoramic
      pose: {position: [-0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair1_right
      intrinsics: *panoramic
      pose: {position: [0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair2_left
      intrinsics: *panoramic
      pose: {position: [-0.100000, -0.050000, 0], yaw_deg: 180}
    - name: pair2_right
      intrinsics: *panoramic
      pose: {position: [-0.100000, 0.050000, 0], yaw_deg: 180}
    - name: pair3_left
      intrinsics: *panoramic
      pose: {position: [0.050000, -0.100000, 0], yaw_deg: 270}
    - name: pair3_right
      intrinsics: *panoramic
      pose: {position: [-0.050000, -0.100000, 0], yaw_deg: 270}
  stereo_pairs:
    - {name: pair0, left: pair0_left, right: pair0_right, calibration: panoramic_pair.yaml}
    - {name: pair1, left: pair1_left, right: pair1_right, calibration: panoramic_pair.yaml}
    - {name: pair2, left: pair2_left, right: pair2_right, calibration: panoramic_pair.yaml}
    - {name: pair3, left: pair3_left, right: pair3_right, calibration: panoramic_pair.yaml}

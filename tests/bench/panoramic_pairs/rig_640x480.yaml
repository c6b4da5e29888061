# The panoramic robot's rig at 640 x 480 per camera (f = 320 px: 90 deg x 74 deg), for the
# four-pair benchmark (panoramic_pairs_bench.cpp): the geometry of share/rigs/panoramic.yaml
# (pairs at 90 deg, baseline 0.1 m), another camera size.
name: panoramic-rig-640x480
rig:
  cameras:
    - name: pair0_left
      intrinsics: &vga {fx: 320, fy: 320, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
    - name: pair0_right
      intrinsics: *vga
      pose: {position: [0.100000, -0.050000, 0], yaw_deg: 0}
    - name: pair1_left
      intrinsics: *vga
      pose: {position: [-0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair1_right
      intrinsics: *vga
      pose: {position: [0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair2_left
      intrinsics: *vga
      pose: {position: [-0.100000, -0.050000, 0], yaw_deg: 180}
    - name: pair2_right
      intrinsics: *vga
      pose: {position: [-0.100000, 0.050000, 0], yaw_deg: 180}
    - name: pair3_left
      intrinsics: *vga
      pose: {position: [0.050000, -0.100000, 0], yaw_deg: 270}
    - name: pair3_right
      intrinsics: *vga
      pose: {position: [-0.050000, -0.100000, 0], yaw_deg: 270}
  stereo_pairs:
    - {name: pair0, left: pair0_left, right: pair0_right, calibration: pair_640x480.yaml}
    - {name: pair1, left: pair1_left, right: pair1_right, calibration: pair_640x480.yaml}
    - {name: pair2, left: pair2_left, right: pair2_right, calibration: pair_640x480.yaml}
    - {name: pair3, left: pair3_left, right: pair3_right, calibration: pair_640x480.yaml}

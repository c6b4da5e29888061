%YAML:1.0
---
# Calibration of the toed-in static-target rig (share/scenes/static_target_verged.yaml), written from
# the scene file in the layout of calib.stereo_calibrate (visionpipe/common/calibration_file.hpp): both
# cameras 3478.26 px, principal point (1223.5, 1023.5), no distortion, centres 100 mm apart, each
# turned by a = atan(0.05 / 0.95) towards the axis. OpenCV's convention p_right = R * p_left + T
# with optical frames (x right, y down, z forward): R = rotation by 2a = 6.0256 deg about y
# (cos 2a = 0.994475138122, sin 2a = 0.104972375691), T = R_right^T (c_left - c_right) in the right
# camera's frame = (-0.1 cos a, 0, 0.1 sin a) m.
image_width: 2448
image_height: 2048
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 3478.26, 0., 1223.5, 0., 3478.26, 1023.5, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 3478.26, 0., 1223.5, 0., 3478.26, 1023.5, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 0.994475138122, 0., 0.104972375691, 0., 1., 0., -0.104972375691, 0., 0.994475138122 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.099861782933, 0., 0.005255883312 ]
length_unit: "m"

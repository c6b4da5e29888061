%YAML:1.0
---
# Calibration of the synthetic static-target rig (share/scenes/static_target.yaml), written by hand
# from the scene file in the layout of calib.stereo_calibrate (visionpipe/common/calibration_file.hpp):
# both cameras 3478.26 px (12 mm lens, 3.45 um pixels), principal point (1223.5, 1023.5), no
# distortion, parallel, the right camera 100 mm to the right of the left one. OpenCV's convention
# p_right = R * p_left + T, so T = (-0.1, 0, 0) m. A real rig replaces this file by the output of
# `calib.stereo_calibrate`.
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
   data: [ 1., 0., 0., 0., 1., 0., 0., 0., 1. ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -0.1, 0., 0. ]
length_unit: "m"

%YAML:1.0
---
# Calibration of one stereo pair of the synthetic panoramic rig (panoramic.yaml beside it): all
# four pairs are alike. Written by hand from the scene file in the layout of
# calib.stereo_calibrate: both cameras f = 200 px, principal point (428.5, 199.5), 858 x 400 px,
# no distortion, parallel, the right camera 100 mm to the right of the left one (OpenCV's
# p_right = R * p_left + T, so T = (-0.1, 0, 0) m). A real rig replaces it by calib.stereo_calibrate's
# output, one file per pair.
image_width: 858
image_height: 400
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 200., 0., 428.5, 0., 200., 199.5, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 200., 0., 428.5, 0., 200., 199.5, 0., 0., 1. ]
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

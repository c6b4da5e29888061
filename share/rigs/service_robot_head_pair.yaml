%YAML:1.0
---
# Calibration of the service robot's head stereo pair (share/scenes/service_robot.yaml: head_left,
# head_right). Written by hand from the scene file in the layout of calib.stereo_calibrate: both
# cameras f = 500 px, principal point (319.5, 239.5), 640 x 480 px, no distortion, parallel (both
# pitched 30 deg down alike), the right camera 120 mm to the right of the left one (OpenCV's
# p_right = R * p_left + T, so T = (-0.12, 0, 0) m). A real head replaces it by
# calib.stereo_calibrate's output.
image_width: 640
image_height: 480
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 500., 0., 319.5, 0., 500., 239.5, 0., 0., 1. ]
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
   data: [ -0.12, 0., 0. ]
length_unit: "m"

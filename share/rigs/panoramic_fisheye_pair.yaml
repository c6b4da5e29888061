%YAML:1.0
---
# Calibration of one stereo pair of the synthetic panoramic rig with fisheye lenses
# (panoramic_fisheye.yaml beside it): all four pairs are alike. Written by hand from the rig file
# in the layout of calib.stereo_calibrate, with camera_model: fisheye (the equidistant model of
# cv::fisheye: D = k1 k2 k3 k4, theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 +
# k4 theta^8), radius f theta_d): both cameras f = 377.46 px, principal point (428.5, 199.5),
# 858 x 400 px, the TUM VI cam0 lens's k1..k4; parallel, the right camera 100 mm to the right of
# the left one (p_right = R * p_left + T, T = (-0.1, 0, 0) m). A real rig replaces it by a
# fisheye calibration (cv::fisheye::stereoCalibrate, or Kalibr's camchain with equidistant
# cameras, which load_stereo_calibration reads), one file per pair.
image_width: 858
image_height: 400
camera_model: fisheye
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 377.46, 0., 428.5, 0., 377.46, 199.5, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 377.46, 0., 428.5, 0., 377.46, 199.5, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 4
   dt: d
   data: [ 0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202, 0.00020293673591811182 ]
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

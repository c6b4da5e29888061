%YAML:1.0
---
# Underwater calibration of one stereo pair of the synthetic panoramic rig, made from
# panoramic_pair.yaml for pipelines/panoramic/land_underwater.yaml: behind a flat port in water (n = 1.333) a
# pinhole camera's focal length grows by n in the paraxial approximation, so f = 200 * 1.333 =
# 266.6 px; principal points, size, R and T as in air. A real rig replaces it by a calibration
# made in water (calib.stereo_calibrate on underwater views of the board).
image_width: 858
image_height: 400
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 266.6, 0., 428.5, 0., 266.6, 199.5, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ 0., 0., 0., 0., 0. ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 266.6, 0., 428.5, 0., 266.6, 199.5, 0., 0., 1. ]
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

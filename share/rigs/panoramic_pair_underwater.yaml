%YAML:1.0
---
# Underwater calibration of one stereo pair of the synthetic panoramic rig (panoramic_pair.yaml in
# air: f = 200 px, 858 x 400, 130 deg across), for pipelines/panoramic/land_underwater.yaml. Each
# camera looks through a thin flat port at its centre (sim.scene's water.flat_port_refraction,
# n = 1.333): a ray at angle w in the water reaches the sensor at angle a, sin a = n sin w, so the
# image radius of a point at tan w = r is 200 tan(asin(1.333 sin(atan r))) px. That is a central
# camera with a radial distortion, which OpenCV's rational model (k1 k2 p1 p2 k3 k4 k5 k6) holds:
#   K: f = 1.333 * 200 = 266.6 px (the paraxial focal length), principal point as in air;
#   D: the rational ratio (1 + k1 r^2 + k2 r^4 + k3 r^6) / (1 + k4 r^2 + k5 r^4 + k6 r^6) fitted by
#      linear least squares to tan(asin(n sin(atan r))) / (n r) on 4000 radii up to 1.02 times the
#      image corner's (r = 0.956: 67.1 deg in air, 43.7 deg in water); largest error 0.0005 px.
# Why the rational model and not OpenCV's fisheye (equidistant) one: the flat port's mapping is
# tan-like near the axis and grows faster than tan towards the rim (a pincushion), which the
# even-power Brown-Conrady polynomial (k1 k2 k3, fitted the same way) misses by up to 7.2 px at
# the corners; the rational model's denominator follows it to 0.0005 px. R and T are as in air (the
# port bends rays at the camera centre, so the centres and the baseline stay). A real rig replaces
# this by a calibration made in water (calib.stereo_calibrate on underwater views of a board,
# flags CALIB_RATIONAL_MODEL).
image_width: 858
image_height: 400
K1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 266.6, 0., 428.5, 0., 266.6, 199.5, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 8
   dt: d
   data: [ -1.167037329, 0.3552917453, 0., 0., -0.01818028948, -1.555480381, 0.7331537679, -0.09733832541 ]
K2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 266.6, 0., 428.5, 0., 266.6, 199.5, 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 8
   dt: d
   data: [ -1.167037329, 0.3552917453, 0., 0., -0.01818028948, -1.555480381, 0.7331537679, -0.09733832541 ]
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

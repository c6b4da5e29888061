# The panoramic robot's eight-camera rig with real wide-angle lenses: panoramic.yaml's poses and
# pairs, but each camera an equidistant fisheye (cv::fisheye's model, `model: fisheye`) instead of
# a distortion-free pinhole. Same 858 x 400 px sensor and principal point; f = 377.46 px puts the
# horizontal border at 65 deg off axis (theta_d(65 deg) f = 429 px), a 130 deg field across, 60.7
# deg up-down, 143.6 deg on the diagonal. Why this model: a pinhole's image radius is f tan(theta),
# which diverges at 90 deg (130 deg across a pinhole needs f = 200 px and stretches the border 5.6x
# radially against the centre, 1 / cos^2 65 deg); a real 130 deg lens maps angle almost linearly to radius,
# which Brown-Conrady's polynomial in tan(theta) cannot follow and the equidistant polynomial in
# theta holds with four small terms.
# k1..k4: the cam0 lens of the TUM VI dataset (Schubert et al. 2018, Kalibr's equidistant fit,
# published in its camchain: 0.0034823894, 0.0007150348, -0.0020532361, 0.0002029367). They are
# per radian of angle, so they carry over to another focal length: at 65 deg they change the radius
# by +0.18 % (0.8 px at the border), a lens close to ideal equidistant, as good fisheyes are.
# Every pair's calibration: panoramic_fisheye_pair.yaml. Used by
# share/scenes/panoramic_robot_fisheye.yaml and pipelines/panoramic/positions-fisheye.yaml.
name: panoramic-fisheye-rig
description: eight 130 deg equidistant fisheye cameras in four parallel stereo pairs at 90 deg, baseline 0.1 m
rig:
  cameras:
    - name: pair0_left
      intrinsics: &panoramic {fx: 377.46, fy: 377.46, cx: 428.5, cy: 199.5, width: 858, height: 400}
      model: fisheye
      fisheye: &lens {k1: 0.0034823894022493434, k2: 0.0007150348452162257, k3: -0.0020532361418706202, k4: 0.00020293673591811182}
      pose: {position: [0.100000, 0.050000, 0], yaw_deg: 0}
    - name: pair0_right
      intrinsics: *panoramic
      model: fisheye
      fisheye: *lens
      pose: {position: [0.100000, -0.050000, 0], yaw_deg: 0}
    - name: pair1_left
      intrinsics: *panoramic
      model: fisheye
      fisheye: *lens
      pose: {position: [-0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair1_right
      intrinsics: *panoramic
      model: fisheye
      fisheye: *lens
      pose: {position: [0.050000, 0.100000, 0], yaw_deg: 90}
    - name: pair2_left
      intrinsics: *panoramic
      model: fisheye
      fisheye: *lens
      pose: {position: [-0.100000, -0.050000, 0], yaw_deg: 180}
    - name: pair2_right
      intrinsics: *panoramic
      model: fisheye
      fisheye: *lens
      pose: {position: [-0.100000, 0.050000, 0], yaw_deg: 180}
    - name: pair3_left
      intrinsics: *panoramic
      model: fisheye
      fisheye: *lens
      pose: {position: [0.050000, -0.100000, 0], yaw_deg: 270}
    - name: pair3_right
      intrinsics: *panoramic
      model: fisheye
      fisheye: *lens
      pose: {position: [-0.050000, -0.100000, 0], yaw_deg: 270}
  stereo_pairs:
    - {name: pair0, left: pair0_left, right: pair0_right, calibration: panoramic_fisheye_pair.yaml}
    - {name: pair1, left: pair1_left, right: pair1_right, calibration: panoramic_fisheye_pair.yaml}
    - {name: pair2, left: pair2_left, right: pair2_right, calibration: panoramic_fisheye_pair.yaml}
    - {name: pair3, left: pair3_left, right: pair3_right, calibration: panoramic_fisheye_pair.yaml}

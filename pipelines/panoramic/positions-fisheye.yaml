# The panoramic paper's binocular experiment (positions.yaml) with real wide-angle lenses: the same
# target at the same 20 random positions per pair (share/scenes/panoramic_robot_fisheye.yaml's
# frames 0-79, the pinhole scene's trajectories), but every camera an equidistant fisheye, 130 deg
# across 858 x 400 px (share/rigs/panoramic_fisheye.yaml: f = 377.46 px, the TUM VI lens's k1..k4).
# Each pair runs the same subgraph (stereo_pair.yaml) with the fisheye calibration
# (share/rigs/panoramic_fisheye_pair.yaml, camera_model: fisheye): stereo.rectify goes through
# cv::fisheye::stereoRectify and cv::fisheye::initUndistortRectifyMap to a pinhole view of
# rectified_focal_px = 200 px, which keeps the whole 130 deg across 858 px (2 atan(429 / 200));
# stereo.rectify_detections moves the renderer's boxes with cv::fisheye::undistortPoints.
#
# Why the equidistant model: a 130 deg lens images the angle theta at radius f theta_d(theta),
# nearly proportional to theta; Brown-Conrady is a polynomial in r = tan theta, which is 2.14 at
# 65 deg and infinite at 90 deg, so it cannot follow the rim without large, unstable terms.
#
#   pair   paper's RMSE (m)   pinhole: rmse_distance_m   fisheye: rmse_distance_m   mean / max 3-D error   mean |e| along / across / up
#   I          0.145                0.0107                     0.0123                9.9 / 31.1 mm          9.7 / 1.0 / 1.0 mm
#   II         0.194                0.0101                     0.0103                9.0 / 20.6 mm          8.8 / 1.0 / 0.9 mm
#   III        0.170                0.0111                     0.0091                8.0 / 17.1 mm          7.9 / 0.9 / 0.9 mm
#   IV         0.174                0.0127                     0.0138               11.5 / 31.1 mm         11.3 / 1.1 / 1.3 mm
# (20 positions each; pinhole: positions.yaml; "along" is the pair's viewing axis.) The issue's
# goal, 0.05 m, holds for every pair. At 200 px the rectified views have the pinhole rig's focal
# length, so the figures are the pinhole's (SGBM's sub-pixel disparity, 8-15 mm along the axis at
# 1.25-1.75 m); the lens's finer centre (377 px per radian) is resampled away. A narrower rectified
# field keeps it: rectified_focal_px 377.46 (97 deg across) with num_disparities 64 (the nearest
# surface, 1.1 m, is then 34 px) gives 0.0068 / 0.0056 / 0.0051 / 0.0054 m, at the price of the
# outer 16.5 deg on each side (--set pair<k>/rectify.rectified_focal_px=377.46 --set
# pair<k>/match.num_disparities=64). Mean NEES 0.16-0.29 (the covariance is cautious, as with pinholes).
# Cost: the pinhole pairs pass through stereo.rectify unchanged; a fisheye pair is remapped, 2 x
# 858 x 400 colour views (tests/bench/rectify_bench.cpp).
# Bounds: tests/pipelines/panoramic/panoramic_fisheye_test.cpp.
#
# Run: visionpipe run pipelines/panoramic/positions-fisheye.yaml --output out/panoramic-positions-fisheye
name: panoramic-positions-fisheye
description: positions.yaml with 130 deg equidistant fisheye lenses, rectified through cv::fisheye
extends: positions.yaml
frames:
  - {rig: ../../share/rigs/panoramic_fisheye.yaml, parent: body}
nodes:
  - id: scene
    params: {scene: ../../share/scenes/panoramic_robot_fisheye.yaml}

  # The same subgraph, the fisheye rig's pairs and calibration; 200 px keeps the 130 deg field.
  - id: pair
    params: {rectified_focal_px: 200}
    for_each:
      rig: ../../share/rigs/panoramic_fisheye.yaml
      each:
        params: {calibration: $calibration, frame: $left_name}
        inputs: {left: scene.image.$left, right: scene.image.$right, boxes: scene.boxes.$left}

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
#   pair   paper's RMSE (m)   pinhole (positions.yaml)   fisheye: rmse_distance_m   mean / max 3-D error
#   I          0.145                0.0107                      FIGURES
# (20 positions each.)
# Bounds: tests/pipelines/panoramic/panoramic_positions_test.cpp.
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

# The panoramic paper's binocular experiment (its section III-A, Fig. 7, Eq. 9): the target robot
# at 20 random positions in a 0.5 m square 1.5 m in front of each pair (share/scenes/
# panoramic_robot.yaml's frames 0-79: pair k's positions are frames 20k-20k+19, where no other
# pair sees it), each pair triangulating it (pairs.yaml: SGBM, the median disparity in the box
# moved to the sphere's centre, camera -> body through the frame tree) and scoring it against the
# truth in the body frame. pair<k>/evaluate reports rmse_distance_m (Eq. 9: the RMSE of the
# distance from the robot's centre) and the per-axis errors.
#
#   pair   paper's RMSE (m)   ours: rmse_distance_m   mean / max 3-D error   mean |e| along / across / up
#   I          0.145                0.0107                9.3 / 17.9 mm            8.8 / 1.4 / 1.7 mm
#   II         0.194                0.0101                9.4 / 16.2 mm            9.2 / 1.2 / 1.2 mm
#   III        0.170                0.0111                9.8 / 22.8 mm            9.3 / 1.9 / 1.2 mm
#   IV         0.174                0.0127               10.7 / 27.3 mm           10.4 / 1.3 / 1.1 mm
# (20 positions each; "along" is the pair's viewing axis: body x for I and III, y for II and IV.)
# The issue's goal, 0.05 m, holds with room: the errors are SGBM's sub-pixel disparity at 1.25-1.75 m
# (f = 200 px, B = 0.1 m: 0.1 px is 8-15 mm along the axis). The paper's Gazebo figures are 11-19x
# ours; its pairs use YOLOv3's boxes, ours the renderer's (a perfect detector).
# Mean NEES 0.27-0.30: the triangulator's covariance (disparity_sigma_px) is cautious here by a
# factor of about 3 in sigma. Bounds: tests/pipelines/panoramic/panoramic_positions_test.cpp.
#
# Boxes: sim.scene's (a perfect detector): this measures each pair's geometry, not a detector.
# Run: visionpipe run pipelines/panoramic/positions.yaml --output out/panoramic-positions
name: panoramic-positions
description: 20 random target positions 1.5 m in front of each of the four pairs, per-pair distance RMSE (Eq. 9)
extends: pairs.yaml
nodes:
  - id: scene
    params: {frames: 80}

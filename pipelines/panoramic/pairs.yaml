# The panoramic robot's four stereo pairs (share/scenes/panoramic_robot.yaml: eight cameras at
# 90 deg), one subgraph instance per pair: pair0 ... pair3, each with its own calibration,
# disparity, triangulated target moved into the body frame, and error (pair<k>/evaluate:
# mean_error_mm in metrics.json).
#
#   scene ─┬─ image.0, image.1, boxes.0 ─ pair0 (stereo_pair.yaml) ─ pair0/to_body ─ pair0/evaluate
#          ├─ image.2, image.3, boxes.2 ─ pair1 ...                                  │
#          ├─ image.4, image.5, ...     ─ pair2 ...       scene.positions_body (body) ┘
#          └─ image.6, image.7, ...     ─ pair3 ...
#
# Every pair's target is expressed in the body frame (x forward, y left, z up) through the frame
# tree below, and compared with sim.scene's positions_body.
name: panoramic-pairs
description: four stereo pairs of the panoramic rig, one subgraph instance each, target error in the body frame
# Pair k's points are in its left rectified frame, named pair<k> (stereo_pair.yaml). The pairs are
# parallel with the right camera on the left camera's x axis (pair_calibration.yaml: R = I), so
# the rectified frame is the left camera's optical frame (x right, y down, z forward). Its pose in
# the body, from the scene's rig: the left camera's position, and the optical-to-body rotation
# Rz(yaw_k) Rz(-90 deg) Rx(-90 deg), i.e. rpy (-90, 0, yaw_k - 90) deg with yaw_k = 90 k deg.
frames:
  - {child: pair0, parent: body, translation: [0.10, 0.05, 0], rpy_deg: [-90, 0, -90]}
  - {child: pair1, parent: body, translation: [-0.05, 0.10, 0], rpy_deg: [-90, 0, 0]}
  - {child: pair2, parent: body, translation: [-0.10, -0.05, 0], rpy_deg: [-90, 0, 90]}
  - {child: pair3, parent: body, translation: [0.05, -0.10, 0], rpy_deg: [-90, 0, 180]}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot.yaml}

  - id: pair
    subgraph: stereo_pair.yaml
    params: {calibration: pair_calibration.yaml, target: 0}
    inputs: {truth: scene.positions_body}   # every instance: the truth in the body frame
    for_each:
      - inputs: {left: scene.image.0, right: scene.image.1, boxes: scene.boxes.0}
      - inputs: {left: scene.image.2, right: scene.image.3, boxes: scene.boxes.2}
      - inputs: {left: scene.image.4, right: scene.image.5, boxes: scene.boxes.4}
      - inputs: {left: scene.image.6, right: scene.image.7, boxes: scene.boxes.6}

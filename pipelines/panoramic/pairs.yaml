# The panoramic robot's four stereo pairs (share/rigs/panoramic.yaml: eight cameras at 90 deg,
# the rig of share/scenes/panoramic_robot.yaml), one subgraph instance per stereo pair of the rig
# (for_each: {rig: ...}): pair0 ... pair3, each with its own calibration, disparity, triangulated
# target moved into the body frame, and error (pair<k>/evaluate: mean_error_mm in metrics.json).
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
# Pair k's points are in its left rectified frame, which is its left camera's optical frame (the
# pairs are parallel with the right camera on the left camera's x axis: R = I in
# share/rigs/panoramic_pair.yaml). The frame tree takes every camera's pose on the body from the
# rig file: frame pair<k>_left at the camera's position, rotated by its roll/pitch/yaw and the
# view-to-optical turn (README "Frame tree").
frames:
  - {rig: ../../share/rigs/panoramic.yaml, parent: body}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot.yaml}

  # One instance per stereo pair of the rig: pair0 ... pair3, each with the pair's calibration
  # from the rig file and its cameras' images ($left, $right: camera indices in rig.cameras).
  - id: pair
    subgraph: stereo_pair.yaml
    params: {target: 0}
    inputs: {truth: scene.positions_body}   # every instance: the truth in the body frame
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, frame: $left_name}
        inputs: {left: scene.image.$left, right: scene.image.$right, boxes: scene.boxes.$left}

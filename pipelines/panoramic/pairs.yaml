# The panoramic robot's four stereo pairs (share/scenes/panoramic_robot.yaml: eight cameras at
# 90 deg), one subgraph instance per pair: pair0 ... pair3, each with its own calibration,
# disparity, triangulated target and error (pair<k>/evaluate: mean_error_mm in metrics.json).
#
#   scene ─┬─ image.0, image.1, boxes.0, positions.0 ─ pair0 (stereo_pair.yaml) ─ pair0/evaluate
#          ├─ image.2, image.3, boxes.2, positions.2 ─ pair1 ...
#          ├─ image.4, image.5, ...                  ─ pair2 ...
#          └─ image.6, image.7, ...                  ─ pair3 ...
#
# Errors are in each pair's left camera frame: moving every position into the body frame needs the
# frame tree, which is not built yet (README, Not yet).
name: panoramic-pairs
description: four stereo pairs of the panoramic rig, one subgraph instance each, per-pair target error
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot.yaml}

  - id: pair
    subgraph: stereo_pair.yaml
    params: {calibration: pair_calibration.yaml, target: 0}
    for_each:
      - inputs: {left: scene.image.0, right: scene.image.1, boxes: scene.boxes.0, truth: scene.positions.0}
      - inputs: {left: scene.image.2, right: scene.image.3, boxes: scene.boxes.2, truth: scene.positions.2}
      - inputs: {left: scene.image.4, right: scene.image.5, boxes: scene.boxes.4, truth: scene.positions.4}
      - inputs: {left: scene.image.6, right: scene.image.7, boxes: scene.boxes.6, truth: scene.positions.6}

# The panoramic robot's four stereo pairs (share/rigs/panoramic.yaml: eight cameras at 90 deg,
# the rig of share/scenes/panoramic_robot.yaml), one subgraph instance per stereo pair of the rig
# (for_each: {rig: ...}): pair0 ... pair3, each with its own calibration,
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

  # One instance per stereo pair of the rig: pair0 ... pair3, each with the pair's calibration
  # from the rig file and its cameras' images ($left, $right: camera indices in rig.cameras).
  - id: pair
    subgraph: stereo_pair.yaml
    params: {target: 0}
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration}
        inputs: {left: scene.image.$left, right: scene.image.$right, boxes: scene.boxes.$left, truth: scene.positions.$left}

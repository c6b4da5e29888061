# The panoramic robot in a formation: two target robots seen by different pairs (robot 0 by pair I,
# robot 1 by pair II; share/scenes/panoramic_formation.yaml), each triangulated and moved into the
# body frame by its pair (stereo_pair.yaml, as in pairs.yaml), and where robot 1 is from robot 0
# (geometry.relative_position: p1 - p0 in the body frame, covariance the sum of the two pairs').
# The same stage on the scene's truth gives the true displacement; `relative_error` scores the one
# against the other (eval.position: 3-D error, the distance error, NEES of the summed covariance).
#
#   scene -> pair0 (robot 0) --\
#         -> pair1 (robot 1) ---> formation (p1 - p0) -> relative_error <- truth_formation <- scene
#
# Measured (40 frames; tests/pipelines/panoramic/panoramic_positions_test.cpp holds the bounds):
# see the README's panoramic section for the figures.
# Run: visionpipe run pipelines/panoramic/formation.yaml --output out/panoramic-formation
name: panoramic-formation
description: two target robots seen by pairs I and II, the displacement of one from the other in the body frame
frames:
  - {rig: ../../share/rigs/panoramic.yaml, parent: body}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_formation.yaml}

  - id: pair
    subgraph: stereo_pair.yaml
    params: {calibration: ../../share/rigs/panoramic_pair.yaml}
    inputs: {truth: scene.positions_body}
    for_each:
      - params: {target: 0, frame: pair0_left}
        inputs: {left: scene.image.0, right: scene.image.1, boxes: scene.boxes.0}
      - params: {target: 1, frame: pair1_left}
        inputs: {left: scene.image.2, right: scene.image.3, boxes: scene.boxes.2}

  - id: formation
    stage: geometry.relative_position
    params: {from_id: 0, to_id: 1}
    inputs: {from: pair0.points_body, to: pair1.points_body}

  - id: truth_formation
    stage: geometry.relative_position
    params: {from_id: 0, to_id: 1}
    inputs: {from: scene.positions_body, to: scene.positions_body}

  - id: relative_error
    stage: eval.position
    params: {truth_ids: [0], log_each_frame: false}
    inputs: {estimate: formation.relative, truth: truth_formation.relative}

# formation.yaml (robot 1, seen by pair II, from robot 0, seen by pair I, in the body frame) with
# each pair's box found by the shipped detector network in the pair's left camera
# (stereo_pair_net.yaml: detect.dnn on share/models/panoramic-robot-net.onnx, score >= 0.3, the
# best box) instead of taken from the renderer.
#
# Measured (40 frames; formation.yaml's renderer boxes beside): robot 1 from robot 0, RMSE 23.7 mm
# (14.2), distance RMSE 14.7 mm (8.5), mean NEES 0.42 (0.35), every frame within the 95 % bound;
# pair I 18.6 mm (9.7), pair II 16.5 mm (10.6), rmse_distance_m 0.0101 / 0.0109 m; no frame
# missed. Bounds: tests/pipelines/panoramic/panoramic_positions_test.cpp.
# Run: visionpipe run pipelines/panoramic/formation-net.yaml --output out/panoramic-formation-net
name: panoramic-formation-net
description: formation.yaml with the trained detector network's boxes
extends: formation.yaml
nodes:
  - id: pair
    subgraph: stereo_pair_net.yaml
    for_each:
      - params: {target: 0, frame: pair0_left}
        inputs: {left: scene.image.0, right: scene.image.1}
      - params: {target: 1, frame: pair1_left}
        inputs: {left: scene.image.2, right: scene.image.3}

# positions.yaml (the paper's 20 random positions in front of each pair) with the boxes found by
# the shipped detector network (share/models/panoramic-robot-net.onnx through detect.dnn, in each
# pair's left camera) instead of the renderer's: the paper's whole chain, detector included.
# Each pair is stereo_pair_net.yaml: the network at its training settings (detector-net.yaml) with
# score_threshold 0.3 and the best box only (one robot per pair).
# Measured (80 frames, the network retrained on every panoramic target): rmse_distance_m per pair
# I-IV 0.0092 / 0.0101 / 0.0122 / 0.0143 m, 20 of 20 positions found in every pair, no false box
# (the robot-only network: 0.0094 / 0.0099 / 0.0112 / 0.0134; the renderer's boxes: 0.0107 /
# 0.0101 / 0.0111 / 0.0127). The README's panoramic section has them beside the other variants.
# Run: visionpipe run pipelines/panoramic/positions-net.yaml --output out/panoramic-positions-net
name: panoramic-positions-net
description: positions.yaml with the trained detector network's boxes
extends: positions.yaml
nodes:
  - id: pair
    subgraph: stereo_pair_net.yaml
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, frame: $left_name}
        inputs: {left: scene.image.$left, right: scene.image.$right}

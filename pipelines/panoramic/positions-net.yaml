# positions.yaml (the paper's 20 random positions in front of each pair) with the boxes found by
# the shipped detector network (share/models/panoramic-robot-net.onnx through detect.dnn, in each
# pair's left camera) instead of the renderer's: the paper's whole chain, detector included.
# Each pair is stereo_pair_net.yaml: the network at its training settings (detector-net.yaml) with
# score_threshold 0.5 and the best box only (one robot per pair).
# Figures (rmse_distance_m per pair beside the renderer's boxes): the README's panoramic section.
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

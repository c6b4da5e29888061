# trajectory.yaml (the target circling the robot twice, fused and tracked) with each pair's boxes
# from the shipped detector network (stereo_pair_net.yaml: detect.dnn in the pair's left camera,
# score >= 0.5, the best box) instead of the renderer's: the paper's second experiment with its
# whole chain, detector included.
# Figures (trajectory RMSE per pair, fused and tracked, beside the renderer's boxes): the README's
# panoramic section. Compare the two:
#   build/bin/visionpipe compare pipelines/panoramic/trajectory.yaml \
#       pipelines/panoramic/trajectory-net.yaml --report out/panoramic/trajectory-detectors
# Run: visionpipe run pipelines/panoramic/trajectory-net.yaml --output out/panoramic-trajectory-net
name: panoramic-trajectory-net
description: trajectory.yaml with the trained detector network's boxes
extends: trajectory.yaml
nodes:
  - id: pair
    subgraph: stereo_pair_net.yaml
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, frame: $left_name}
        inputs: {left: scene.image.$left, right: scene.image.$right}

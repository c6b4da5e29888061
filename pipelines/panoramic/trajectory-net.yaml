# trajectory.yaml (the target circling the robot twice, fused and tracked) with each pair's boxes
# from the shipped detector network (stereo_pair_net.yaml: detect.dnn in the pair's left camera,
# score >= 0.3, the best box, a 4 px box-centre sigma) instead of the renderer's: the paper's second
# experiment with its whole chain, detector included.
# Measured (80 frames, the network retrained on every panoramic target): RMSE per pair 26.8-30.5 mm
# (26 frames each, no false box), fused 20.4 mm, tracked 17.7 mm, one track, mean NEES 2.0 fused,
# 1.7 tracked (the first network: 29.0-29.9 / 21.3 / 19.0 mm; the renderer's boxes, trajectory.yaml:
# 23.6-24.1 / 20.3 / 14.6 mm). The README's panoramic section has them beside the other variants. Compare the two:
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

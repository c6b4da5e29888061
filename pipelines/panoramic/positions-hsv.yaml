# positions-net.yaml (the paper's 20 random positions in front of each pair, the whole chain with a
# detector) with each pair's boxes from stereo_pair_hsv.yaml instead of the network: the detector
# variants side by side,
#   visionpipe compare pipelines/panoramic/positions-net.yaml pipelines/panoramic/positions-hogcn.yaml \
#     pipelines/panoramic/positions-hsv.yaml --output out/panoramic-detectors
# Figures: the README's panoramic section.
name: panoramic-positions-hsv
description: positions-net.yaml with the boxes of stereo_pair_hsv.yaml
extends: positions-net.yaml
nodes:
  - id: pair
    subgraph: stereo_pair_hsv.yaml

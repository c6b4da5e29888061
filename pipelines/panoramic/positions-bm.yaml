# positions.yaml (the paper's 20 random positions per pair) with the pairs matched by
# block matching (stereo_pair_bm.yaml), to compare with SGBM:
#   visionpipe compare pipelines/panoramic/positions.yaml pipelines/panoramic/positions-bm.yaml \
#     pipelines/panoramic/positions-gc.yaml --output out/panoramic-matchers
# Figures: the README's panoramic section.
name: panoramic-positions-bm
description: positions.yaml with block matching
extends: positions.yaml
nodes:
  - id: pair
    subgraph: stereo_pair_bm.yaml

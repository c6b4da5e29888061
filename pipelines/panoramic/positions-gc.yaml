# positions.yaml (the paper's 20 random positions per pair) with the pairs matched by
# graph cuts in the target's region (stereo_pair_gc.yaml), to compare with SGBM:
#   visionpipe compare pipelines/panoramic/positions.yaml pipelines/panoramic/positions-bm.yaml \
#     pipelines/panoramic/positions-gc.yaml --output out/panoramic-matchers
# Figures: the README's panoramic section.
name: panoramic-positions-gc
description: positions.yaml with graph cuts in the target region
extends: positions.yaml
nodes:
  - id: pair
    subgraph: stereo_pair_gc.yaml

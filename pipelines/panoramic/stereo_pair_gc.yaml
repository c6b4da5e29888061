# stereo_pair.yaml with graph cuts (stereo.gc, alpha-expansion) in place of SGBM, in the base's
# region around the target (detect.roi on the rectified box, grown by 25 %; the matcher keeps
# 16 px of context and the disparity range beside it): graph cuts over the whole 858 x 400 view
# would take seconds a pair. Everything else is the base's.
name: panoramic-stereo-pair-gc
description: stereo_pair.yaml with graph-cut matching in the target's region
extends: stereo_pair.yaml
subgraph: {}   # a subgraph file: the base's inputs, params and outputs
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: $num_disparities}

# stereo_pair.yaml with block matching (stereo.bm, OpenCV's StereoBM) in place of SGBM: the fast,
# local matcher, in the base's target region. Its 15 px window is the smallest that fills the target's round, weakly textured
# surface (the default 21 px blurs its rim into the background). Everything else is the base's.
name: panoramic-stereo-pair-bm
description: stereo_pair.yaml with block matching
extends: stereo_pair.yaml
subgraph: {}   # a subgraph file: the base's inputs, params and outputs
nodes:
  - id: match
    stage: stereo.bm
    params: {num_disparities: $num_disparities, block_size: 15}

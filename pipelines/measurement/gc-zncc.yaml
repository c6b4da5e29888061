# Graph cuts (stereo.gc) with the zncc data term, on tsukuba at 320x240 grey (base.yaml sets the
# pair, its size and the scoring); the matcher node is the only change.
# The ZNCC term: 5x5 windows, 1 grey level per 1/32 of (1 - ZNCC), capped at data_truncation
# (20); the smoothness of gc-bt.yaml, as gc-rank.yaml. Measured at 320x240 grey, plain -> right
# view altered (radiometric-gc-zncc.yaml): tsukuba 4.65 -> 5.40, venus 2.31 -> 2.30, sawtooth
# 2.34 -> 2.30, map 0.70 -> 0.68, cones 7.43 -> 7.56, teddy 11.83 -> 12.46 %: behind census on every
# pair (the window smooths the cost across depth edges), so not the default.
# Run: build/bin/visionpipe run pipelines/measurement/gc-zncc.yaml --output out/gc-zncc
extends: base.yaml
name: measurement-gc-zncc
description: Graph cuts (stereo.gc, zncc data term, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: zncc, lambda: 10, smoothness_width: 0, edge_threshold: 8, edge_factor: 2, max_cycles: 3, smoothness: potts, search: full}

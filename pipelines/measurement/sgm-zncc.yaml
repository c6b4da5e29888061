# Our own semi-global matcher (stereo.sgm) with the zncc data term instead of census, on tsukuba at
# 320x240 grey (base.yaml sets the pair, its size and the scoring); the matcher node is the only
# change. The ZNCC term: 5x5 windows, p1, p2 at their census defaults (in 1/32 of 1 - ZNCC).
# Measured at 320x240 grey (as sgm-rank.yaml), plain -> right view altered
# (radiometric-sgm-zncc.yaml): tsukuba 6.29 -> 7.96, venus 2.36 -> 2.38, sawtooth 2.51 -> 2.50,
# map 0.91 -> 1.23, cones 6.87 -> 6.90, teddy 9.54 -> 10.72 %: behind census (sgm.yaml) on every
# pair; p1 40, p2 128 narrow the gap (native tsukuba 5.46 %) without closing it.
# Run: build/bin/visionpipe run pipelines/measurement/sgm-zncc.yaml --output out/sgm-zncc
extends: base.yaml
name: measurement-sgm-zncc
description: Semi-global matching (stereo.sgm, zncc data term, 8 paths, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16, data_term: zncc}

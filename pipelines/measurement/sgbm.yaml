# Semi-global matching on tsukuba at 320x240 grey; reads the shared data folder (see base.yaml).
# The matcher node is the only change from base.yaml: a different `stage` replaces the node's stage
# and params.
# Measured: 5.7 % bad > 1 px on nonocc at 320x240 (5.2 % at the native 384x288, native-sgbm.yaml).
# Run: build/bin/visionpipe run pipelines/measurement/sgbm.yaml --output out/sgbm
#      ... --set match.mode=hh   for Hirschmueller's full 8-path variant
extends: base.yaml
name: measurement-sgbm
description: StereoSGBM (block 5, P1 = 8*25, P2 = 32*25, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.sgbm
    params: {num_disparities: 16, block_size: 5, p1: 200, p2: 800}

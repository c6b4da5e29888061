# Zero-mean NCC window matching with a left-right check (stereo.ncc: block 9, 16 disparities,
# sub-pixel, left-right check 1 px) on tsukuba; reads the shared data folder (see base.yaml, which
# sets the pair, its size and the scoring). The matcher node is the only change from base.yaml.
# Measured with base.yaml's 320x240 grey pair: 15.3 % bad > 1 px on nonocc, holes counted as bad
# (bm.yaml 15.2 %, sgbm.yaml 5.7 %, gc.yaml 3.1 %), at 92 % density: the left-right check refuses
# 5095 pixels, min_stddev 2139 textureless ones. At the native 384x288 on the six shared pairs:
# tests/plugins/stereo/ncc_test.cpp (MiddleburyAccuracyBounds).
# Run: build/bin/visionpipe run pipelines/measurement/ncc.yaml --output out/ncc
#      ... --set match.disp12_max_diff=-1   without the left-right check (denser, more outliers)
extends: base.yaml
name: measurement-ncc
description: Zero-mean NCC (stereo.ncc, block 9, 16 disparities, left-right check) on Middlebury tsukuba, scored against its ground truth.
nodes:
  - id: match
    stage: stereo.ncc
    params: {num_disparities: 16, block_size: 9}

# StereoSGBM at tsukuba's native 384x288 (see native.yaml). Expected (shared data README): 5.3 %
# bad > 1 px on nonocc (mode: hh: 4.5 %).
# Run: build/bin/visionpipe run pipelines/measurement/native-sgbm.yaml --output out/native-sgbm
extends: native.yaml
name: measurement-native-sgbm
description: StereoSGBM (block 5, P1 = 8*25, P2 = 32*25, 16 disparities) on Middlebury tsukuba at its native 384x288, scored against its ground truth.
nodes:
  - id: match
    stage: stereo.sgbm
    params: {num_disparities: 16, block_size: 5, p1: 200, p2: 800}
    inputs: {left: left.image, right: right.image}

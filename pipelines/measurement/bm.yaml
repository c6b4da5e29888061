# Block matching (cv::StereoBM, block 11, 16 disparities) on tsukuba at 320x240 grey; reads the
# shared data folder (see base.yaml, which this file repeats: the base's matcher is this one, so
# that the three variants bm / sgbm / gc read alike).
# Measured: 15.2 % bad > 1 px on nonocc at 320x240 (12.9 % at the native 384x288, native.yaml).
# Run: build/bin/visionpipe run pipelines/measurement/bm.yaml --output out/bm
extends: base.yaml
name: measurement-bm
description: StereoBM (block 11, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    params: {num_disparities: 16, block_size: 11}

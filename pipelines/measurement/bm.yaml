# Block matching (cv::StereoBM, block 11) on tsukuba; reads the shared data folder (see base.yaml).
# Expected (shared data README, OpenCV called directly): 12.9 % bad > 1 px on nonocc.
# Run: build/bin/visionpipe run pipelines/measurement/bm.yaml --output out/bm
extends: base.yaml
name: measurement-bm
description: StereoBM (block 11, 16 disparities) on Middlebury tsukuba, scored against its ground truth.
nodes:
  - id: match
    params: {num_disparities: 16, block_size: 11}

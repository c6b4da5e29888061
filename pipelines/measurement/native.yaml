# The measurement pipeline at the pair's native resolution (tsukuba 384x288 grey), for the figures
# of the shared data's README (OpenCV called directly): StereoBM (block 11) 12.9 % bad > 1 px on
# nonocc. It is base.yaml without the two resize nodes; the ground truth then has the map's size
# (resize_ground_truth stays on and does nothing).
# Run: build/bin/visionpipe run pipelines/measurement/native.yaml --output out/native-bm
#      native-sgbm.yaml for StereoSGBM (README: 5.3 %).
extends: base.yaml
name: measurement-native-bm
description: StereoBM (block 11, 16 disparities) on Middlebury tsukuba at its native 384x288, scored against its ground truth.
remove: [small_left, small_right]
nodes:
  - id: match
    inputs: {left: left.image, right: right.image}

# stereo.sgm's two views, the left-right check and speckle removal as stages of their own
# (stereo.lr_check, stereo.remove_small_segments: any matcher's maps can go through them), on
# tsukuba at 320x240 grey (base.yaml); the score and the saved map take the filtered map.
#
#   small_left/right -> match (view: left) --------\
#                    -> match_right (view: right) --> check (stereo.lr_check) -> despeckle -> score, save
# Measured: 5.98 % bad > 1 px nonocc with the holes counted as bad, at 96.8 % density (sgm.yaml
# without the filters: 4.31 % at 100 %; both with stereo.sgm's 3x3 median; before it 7.21 % at
# 95.4 % and 5.00 %): the check removes 4397 pixels, the speckle filter 760.
# Run: build/bin/visionpipe run pipelines/measurement/sgm-lr.yaml --output out/sgm-lr
extends: base.yaml
name: measurement-sgm-lr
description: stereo.sgm (16 disparities) for both views, stereo.lr_check (1 px) and stereo.remove_small_segments (100 px, 1 px) on Middlebury tsukuba at 320x240.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16}

  - id: match_right
    stage: stereo.sgm
    params: {num_disparities: 16, view: right}
    inputs: {left: small_left.image, right: small_right.image}

  - id: check
    stage: stereo.lr_check
    params: {max_difference: 1}
    inputs: {left: match.disparity, right: match_right.disparity}

  - id: despeckle
    stage: stereo.remove_small_segments
    params: {max_size: 100, max_difference: 1}
    inputs: {disparity: check.disparity}

  - id: score
    inputs: {disparity: despeckle.disparity}

  - id: save
    inputs: {disparity: despeckle.disparity}

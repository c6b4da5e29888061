# SGBM followed by the WLS post-filter (cv::ximgproc) with left-right confidence, on tsukuba at
# 320x240 grey (see base.yaml): a second matcher node computes the right view's disparity with the
# same parameters (view: right), and the evaluation scores the filtered map instead of the raw one.
# Measured with the default lambda 8000 / sigma_color 1.5: 7.10 % bad > 1 px on nonocc against
# 5.67 % unfiltered (density 99.7 % against 98.4 %): WLS fills holes but over-smooths this small
# scene; tune lambda with --set wls.lambda=... At tsukuba's native 384x288 it measured 7.10 %
# against 5.22 % unfiltered.
# Run: build/bin/visionpipe run pipelines/measurement/sgbm-wls.yaml --output out/sgbm-wls
extends: sgbm.yaml
name: measurement-sgbm-wls
description: StereoSGBM + WLS filter with left-right confidence on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match_right
    stage: stereo.sgbm
    params: {num_disparities: 16, block_size: 5, p1: 200, p2: 800, view: right}
    inputs: {left: small_left.image, right: small_right.image}
  - id: wls
    stage: stereo.wls_filter
    inputs: {disparity: match.disparity, left: small_left.image, right_disparity: match_right.disparity}
  - id: score
    inputs: {disparity: wls.disparity}
  - id: save
    inputs: {disparity: wls.disparity}

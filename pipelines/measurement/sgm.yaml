# Our own semi-global matcher (stereo.sgm: census 5x5, 8 paths, P2 adapted to the intensity
# gradient) on tsukuba at 320x240 grey (base.yaml sets the pair, its size and the scoring); the
# matcher node is the only change. Defaults: census 5x5, P1 20, P2 64 lowered across
# intensity edges with T = 16 grey levels, no uniqueness test, sub-pixel, 3x3 median; chosen on
# the six shared pairs at 320 px width (P1 4-24, P2 48-96, windows 5 and 7, T 0/8/16/32 tried;
# rank and zncc terms: sgm-rank.yaml, sgm-zncc.yaml, both behind census on every pair).
# Measured at 320x240 grey (nonocc bad > 1 px, invalid counted as bad): tsukuba 4.31, venus 0.94,
# sawtooth 0.89, map 0.30, cones 4.33, teddy 5.84 % (without the median: 5.00, 1.07, 0.96, 0.39,
# 4.67, 6.24 %; OpenCV SGBM, sgbm.yaml: 5.67, 3.86, 4.39, 15.47, 14.46, 18.44 %). At native size
# (tests/plugins/stereo/sgm_test.cpp, P2 scaled to the width: smoothness_width 320, so these
# 320x240 figures keep P2 64): 4.38, 0.80, 0.82, 0.23, 3.26, 5.81 % (P2 as given 4.33, 0.85, 0.91,
# 0.20, 3.31, 5.95 %; without the median 5.62, 0.99, 1.05, 0.29, 3.52, 6.42 %; ELAS: 5.28, 4.60,
# 3.12, 4.32, 7.07, 11.27 %).
# Run: build/bin/visionpipe run pipelines/measurement/sgm.yaml --output out/sgm
# One report beside BM/SGBM/GC, plain and altered (the altered runs read another right input):
#   build/bin/visionpipe compare pipelines/measurement/{bm,sgbm,gc,gc-bt,gc-rank,gc-zncc,sgm,sgm-rank,sgm-zncc}.yaml \
#     pipelines/measurement/radiometric-{sgbm,gc,gc-bt,gc-rank,gc-zncc,sgm,sgm-rank,sgm-zncc}.yaml \
#     --allow-different-inputs --report out/census
extends: base.yaml
name: measurement-sgm
description: Semi-global matching (stereo.sgm, census 5x5, 8 paths, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16}

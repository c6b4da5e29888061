# Our own semi-global matcher (stereo.sgm) with the rank data term instead of census, on tsukuba at
# 320x240 grey (base.yaml sets the pair, its size and the scoring); the matcher node is the only
# change. The rank term: 5x5 rank transform (stereo.sgm's rank_window default), p1, p2 at their
# census defaults. Measured at 320x240 grey (nonocc bad > 1 px, invalid counted as bad), plain ->
# right view altered (radiometric-sgm-rank.yaml): tsukuba 5.17 -> 8.60, venus 0.94 -> 1.03,
# sawtooth 1.18 -> 1.20, map 0.33 -> 1.17, cones 5.13 -> 5.26, teddy 6.36 -> 8.16 %. Census
# (sgm.yaml: 4.31, 0.94, 0.89, 0.30, 4.33, 5.84 %) wins or ties every pair, plain and altered,
# so it stays the default. The three terms in
# one report:
#   build/bin/visionpipe compare pipelines/measurement/sgm{,-rank,-zncc}.yaml \
#     pipelines/measurement/radiometric-sgm{,-rank,-zncc}.yaml --allow-different-inputs --report out/sgm-terms
# Run: build/bin/visionpipe run pipelines/measurement/sgm-rank.yaml --output out/sgm-rank
extends: base.yaml
name: measurement-sgm-rank
description: Semi-global matching (stereo.sgm, rank data term, 8 paths, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16, data_term: rank}

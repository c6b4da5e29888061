# Graph cuts (stereo.gc) with the rank data term, on tsukuba at 320x240 grey (base.yaml sets the
# pair, its size and the scoring); the matcher node is the only change.
# The rank term: 7x7 rank transform, 2 grey levels per rank level of difference, capped at
# data_truncation (20); the smoothness of gc-bt.yaml (issue 5's: lambda 10 at any size, edge
# factor 2), under which these figures were measured. Measured at 320x240 grey (nonocc bad > 1
# px, invalid counted as bad; the pairs as in radiometric.yaml's table), plain -> right view
# altered (radiometric-gc-rank.yaml): tsukuba 3.56 -> 6.91, venus 0.93 -> 1.35, sawtooth 1.15 ->
# 1.19, map 0.75 -> 1.34, cones 5.98 -> 5.92, teddy 8.74 -> 10.29 %. Census with the same
# smoothness won five pairs and every altered one (radiometric.yaml's note); census is now the
# default (gc.yaml, with a stronger, width-scaled smoothness). With the default smoothness rank
# gives 2.83 -> 2.80 % on native tsukuba (census 2.77 %; tests/plugins/stereo/gc). The terms in one report:
#   build/bin/visionpipe compare pipelines/measurement/{gc,gc-bt,gc-rank,gc-zncc}.yaml \
#     pipelines/measurement/radiometric-gc{,-bt,-rank,-zncc}.yaml --allow-different-inputs --report out/gc-terms
# Run: build/bin/visionpipe run pipelines/measurement/gc-rank.yaml --output out/gc-rank
extends: base.yaml
name: measurement-gc-rank
description: Graph cuts (stereo.gc, rank data term, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: rank, lambda: 10, smoothness_width: 0, edge_threshold: 8, edge_factor: 2, max_cycles: 3, smoothness: potts, search: full}

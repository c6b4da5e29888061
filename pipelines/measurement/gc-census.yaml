# Graph cuts (stereo.gc) with the census data term instead of Birchfield-Tomasi, on tsukuba at
# 320x240 grey (base.yaml sets the pair, its size and the scoring); the matcher node is the only
# change. The census term: a 5x5 census window, 3 grey levels per differing
# bit, capped at data_truncation (20); lambda and the rest as gc.yaml.
# Measured at 320x240 grey (nonocc bad > 1 px, invalid counted as bad; the pairs as in
# radiometric.yaml's table), census vs Birchfield-Tomasi (gc.yaml):
#   tsukuba 4.71 vs 3.11, venus 0.85 vs 3.04, sawtooth 0.83 vs 0.86, map 0.32 vs 0.58,
#   cones 4.71 vs 9.39, teddy 7.73 vs 17.44 %; with the right view altered (radiometric-gc-census.yaml)
#   census loses at most 0.6 points where bt collapses to 94-99 %.
# Census is not stereo.gc's default because it loses tsukuba (at native size, colour: 3.26 % vs
# 1.91 %, where the 2.5 % goal of issue 5 holds only with bt). Window 3 or 7 and weights 1-4 were
# tried: none keeps tsukuba below bt's figure.
# Run: build/bin/visionpipe run pipelines/measurement/gc-census.yaml --output out/gc-census
extends: base.yaml
name: measurement-gc-census
description: Graph cuts (stereo.gc, census data term, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: census}

# Graph cuts (stereo.gc) with the census data term instead of Birchfield-Tomasi, on tsukuba at
# 320x240 grey (base.yaml sets the pair, its size and the scoring); the matcher node is the only
# change. FIGURES_GC_CENSUS
# Run: build/bin/visionpipe run pipelines/measurement/gc-census.yaml --output out/gc-census
extends: base.yaml
name: measurement-gc-census
description: Graph cuts (stereo.gc, census data term, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: census}

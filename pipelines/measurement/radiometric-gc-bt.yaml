# Graph cuts with the Birchfield-Tomasi term and issue 5's energy (as gc-bt.yaml) on tsukuba at
# 320x240 with the right view altered radiometrically (see radiometric.yaml); the matcher node is
# the only change.
# Measured on tsukuba: 94.30 % bad > 1 px nonocc (unaltered, gc-bt.yaml: 3.11 %): the
# raw-intensity data term collapses; the other pairs: the table in radiometric.yaml.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric-gc-bt.yaml --output out/radiometric-gc-bt
extends: radiometric.yaml
name: measurement-radiometric-gc-bt
description: Graph cuts (stereo.gc, Birchfield-Tomasi data term, issue 5's energy, 16 disparities) on Middlebury tsukuba at 320x240 with the right view's exposure, response and vignetting changed.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: bt, lambda: 10, smoothness_width: 0, edge_threshold: 8, edge_factor: 2, max_cycles: 3, smoothness: potts, search: full}

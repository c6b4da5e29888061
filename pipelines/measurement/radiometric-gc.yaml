# Graph cuts (stereo.gc at its defaults, as gc.yaml: census) on tsukuba at 320x240 with the right
# view altered radiometrically (see radiometric.yaml); the matcher node is the only change.
# Measured on tsukuba: 2.87 % bad > 1 px nonocc (unaltered, gc.yaml: 2.86 %); Birchfield-Tomasi
# collapses to 94.30 % on the same pair (radiometric-gc-bt.yaml); the other pairs: the table in
# radiometric.yaml.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric-gc.yaml --output out/radiometric-gc
extends: radiometric.yaml
name: measurement-radiometric-gc
description: Graph cuts (stereo.gc, alpha-expansion, 16 disparities, default energy) on Middlebury tsukuba at 320x240 with the right view's exposure, response and vignetting changed.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16}

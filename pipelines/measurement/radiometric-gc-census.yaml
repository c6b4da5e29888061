# Graph cuts with the census data term (as gc-census.yaml) on tsukuba at 320x240 with the right
# view altered radiometrically (see radiometric.yaml); the matcher node is the only change.
# Measured on tsukuba: 4.88 % bad > 1 px nonocc (unaltered, gc-census.yaml: 4.71 %; stereo.gc with
# its default bt term: 94.30 %); the other pairs: the table in radiometric.yaml.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric-gc-census.yaml --output out/radiometric-gc-census
extends: radiometric.yaml
name: measurement-radiometric-gc-census
description: Graph cuts (stereo.gc, census data term, 16 disparities) on Middlebury tsukuba at 320x240 with the right view's exposure, response and vignetting changed.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 16, data_term: census}

# stereo.sgm at its defaults (as sgm.yaml) on tsukuba at 320x240 with the right view altered
# radiometrically (see radiometric.yaml); the matcher node is the only change.
# Measured on tsukuba: 4.45 % bad > 1 px nonocc (unaltered, sgm.yaml: 4.31 %; before the median
# filter 5.00 -> 5.35 %; OpenCV SGBM 5.67 -> 17.02 %); the other pairs: the table in radiometric.yaml.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric-sgm.yaml --output out/radiometric-sgm
extends: radiometric.yaml
name: measurement-radiometric-sgm
description: Semi-global matching (stereo.sgm, census 5x5, 8 paths, 16 disparities) on Middlebury tsukuba at 320x240 with the right view's exposure, response and vignetting changed.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16}

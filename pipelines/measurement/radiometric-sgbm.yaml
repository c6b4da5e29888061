# Semi-global matching (StereoSGBM, as sgbm.yaml) on tsukuba at 320x240 with the right view
# altered radiometrically (see radiometric.yaml); the matcher node is the only change.
# Measured on tsukuba: 17.02 % bad > 1 px nonocc (unaltered, sgbm.yaml: 5.67 %); the other pairs:
# the table in radiometric.yaml.
# Run: build/bin/visionpipe run pipelines/measurement/radiometric-sgbm.yaml --output out/radiometric-sgbm
extends: radiometric.yaml
name: measurement-radiometric-sgbm
description: StereoSGBM (block 5, P1 = 8*25, P2 = 32*25, 16 disparities) on Middlebury tsukuba at 320x240 with the right view's exposure, response and vignetting changed.
nodes:
  - id: match
    stage: stereo.sgbm
    params: {num_disparities: 16, block_size: 5, p1: 200, p2: 800}

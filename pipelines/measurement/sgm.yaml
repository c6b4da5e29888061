# Our own semi-global matcher (stereo.sgm: census 5x5, 8 paths, P2 adapted to the intensity
# gradient) on tsukuba at 320x240 grey (base.yaml sets the pair, its size and the scoring); the
# matcher node is the only change. FIGURES_SGM
# Run: build/bin/visionpipe run pipelines/measurement/sgm.yaml --output out/sgm
extends: base.yaml
name: measurement-sgm
description: Semi-global matching (stereo.sgm, census 5x5, 8 paths, 16 disparities) on Middlebury tsukuba at 320x240, scored against its resampled ground truth.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 16}

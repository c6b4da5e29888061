# Our semi-global matcher (stereo.sgm at its defaults: census 5x5, 8 paths, 3x3 median; 112
# disparities) on the harder synthetic pair of synthetic-hard-base.yaml; the matcher node is the
# only change.
# Measured: synthetic-hard-base.yaml's table.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-hard-sgm.yaml --output out/hard-sgm
extends: synthetic-hard-base.yaml
name: measurement-synthetic-hard-sgm
description: Semi-global matching (stereo.sgm defaults) on a harder synthetic 560x380 grey pair rendered by sim.scene, scored against the scene's exact disparity.
nodes:
  - id: match
    stage: stereo.sgm
    params: {num_disparities: 112}

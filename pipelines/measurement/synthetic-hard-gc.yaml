# Graph cuts (stereo.gc at its defaults: census, the support points' search band; 112 disparities)
# on the harder synthetic pair of synthetic-hard-base.yaml; the matcher node is the only change.
# Measured: synthetic-hard-base.yaml's table.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-hard-gc.yaml --output out/hard-gc
extends: synthetic-hard-base.yaml
name: measurement-synthetic-hard-gc
description: Graph cuts (stereo.gc defaults) on a harder synthetic 560x380 grey pair rendered by sim.scene, scored against the scene's exact disparity.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 112}

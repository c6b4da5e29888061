# Graph cuts (stereo.gc at its defaults: census, the support points' search band; 112 disparities)
# on the harder synthetic pair of synthetic-hard-base.yaml; the matcher node is the only change.
# Measured: synthetic-hard-base.yaml's table. Probes with the Potts smoothness (the defaults before
# truncated linear; bad > 1 px, all pixels / the textured surfaces / the plain wall): lambda 7
# (gc_lambda 9 at this width) 49.11 / 5.09 / 63.46 %, lambda 14 57.12 / 13.04 / 83.47 %; truncated
# linear with lambda 14 (a jump costing 28) 59.70 / 13.97 / 90.11 %; with lambda 7, the default now,
# 53.85 / 5.55 / 83.47 %.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-hard-gc.yaml --output out/hard-gc
extends: synthetic-hard-base.yaml
name: measurement-synthetic-hard-gc
description: Graph cuts (stereo.gc defaults) on a harder synthetic 560x380 grey pair rendered by sim.scene, scored against the scene's exact disparity.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 112}

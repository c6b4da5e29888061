# Graph cuts (stereo.gc at its defaults: census, the support points' search band; 112 disparities)
# on the harder synthetic pair of synthetic-hard-base.yaml; the matcher node is the only change.
# Measured: synthetic-hard-base.yaml's table. Probes, not defaults (bad > 1 px, all pixels / the
# textured surfaces / the plain wall): --set match.lambda=7 (gc_lambda 9 at this width, the default
# gives 17) 49.11 / 5.09 / 63.46 %, against 57.12 / 13.04 / 83.47 % at the defaults;
# --set match.smoothness=truncated_linear 59.70 / 13.97 / 90.11 %.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-hard-gc.yaml --output out/hard-gc
extends: synthetic-hard-base.yaml
name: measurement-synthetic-hard-gc
description: Graph cuts (stereo.gc defaults) on a harder synthetic 560x380 grey pair rendered by sim.scene, scored against the scene's exact disparity.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 112}

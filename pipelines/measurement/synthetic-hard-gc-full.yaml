# Graph cuts (stereo.gc) searching every disparity at every pixel (search: full) on the harder
# synthetic pair; otherwise synthetic-hard-gc.yaml (the default searches each pixel's band around
# the support points' prior).
# Measured: synthetic-hard-base.yaml's table.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-hard-gc-full.yaml --output out/hard-gc-full
extends: synthetic-hard-gc.yaml
name: measurement-synthetic-hard-gc-full
description: Graph cuts (stereo.gc, search full) on a harder synthetic 560x380 grey pair rendered by sim.scene, scored against the scene's exact disparity.
nodes:
  - id: match
    params: {search: full}

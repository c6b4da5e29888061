# Graph cuts (stereo.gc, its default energy, 48 disparities) on the synthetic pair of
# synthetic-base.yaml; the matcher node is the only change. stereo.gc does not declare the
# working-distance parameters (yet), so this variant sets none.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-gc.yaml --output out/synthetic-gc
#      (several seconds: alpha-expansion over 48 labels)
extends: synthetic-base.yaml
name: measurement-synthetic-gc
description: Graph cuts (stereo.gc) on a synthetic 320x240 grey pair rendered by sim.scene, scored against the scene's exact disparity.
nodes:
  - id: match
    stage: stereo.gc
    params: {num_disparities: 48}

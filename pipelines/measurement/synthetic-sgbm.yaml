# StereoSGBM (block 5, P1 = 8*25, P2 = 32*25, 48 disparities) on the synthetic pair of
# synthetic-base.yaml; the matcher node is the only change (a different `stage` replaces the
# node's stage and params, so the working-distance parameters are declared again).
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-sgbm.yaml --output out/synthetic-sgbm
extends: synthetic-base.yaml
name: measurement-synthetic-sgbm
description: StereoSGBM on a synthetic 320x240 grey pair rendered by sim.scene, scored against the scene's exact disparity.
nodes:
  - id: match
    stage: stereo.sgbm
    params:
      num_disparities: 48
      block_size: 5
      p1: 200
      p2: 800
      working_distance_m: 0.92
      baseline_m: 0.1
      horizontal_fov_deg: 56.145
      image_width_px: 320

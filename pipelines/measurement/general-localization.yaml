# Target localisation from an UNRECTIFIED pair, scored against ground truth: the static-target
# general-triangulation pipeline (pipelines/static-target/general.yaml: Hough circles in ROIs of both
# full-resolution images, geometry.triangulate_general's closed form from R, T and the focal
# lengths, eval.position against sim.scene's true ball centres) on a rig whose cameras are TOED IN
# by 3.01 deg each (share/scenes/static_target_verged.yaml, calibration verged_calibration.yaml).
# What this adds to general.yaml: there the synthetic pair is parallel (R = identity), so the
# general formula is only exercised in its rectified special case; here R is a 6.03 deg rotation
# and no rectification could be skipped by accident.
# Measured over the 10 positions: mean error 0.15 mm, worst 0.22 mm (general.yaml on the parallel
# pair: 0.59 mm on 3 frames); with the parallel calibration instead of this one, 2.15 m off. Figures in
# <output>/metrics.json (node evaluate), per frame in errors.csv, positions in positions.csv.
# Run: build/bin/visionpipe run pipelines/measurement/general-localization.yaml --output out/general-verged
#      (about 2 s per frame: two 2448x2048 renders)
extends: ../static-target/general.yaml
name: measurement-general-localization
description: >
  Ball localised by general (non-rectified) two-view triangulation on a toed-in synthetic pair,
  error against the scene's ground truth.
nodes:
  - id: scene
    params: {scene: ../../share/scenes/static_target_verged.yaml}
  - id: calibration
    params: {calibration: verged_calibration.yaml}

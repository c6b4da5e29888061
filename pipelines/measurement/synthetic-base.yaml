# The measurement comparison on a SYNTHETIC pair with exact ground truth: sim.scene renders
# share/scenes/measurement_pair.yaml (320x240 grey, baseline 0.1 m, f = 300 px: a textured box,
# ball and post on a floor before a wall; disparities 7.5..about 31 px) together with the exact
# disparity f*B/Z of the left view, which eval.disparity takes on its ground_truth input instead of
# a file (no masks: every pixel with a surface is scored; occluded pixels included, so the "all"
# figures of Middlebury are the comparable ones).
#
#   scene -> image0, image1 -> match (stereo.bm) -> score (eval.disparity) -> <output>/metrics.json,
#        \-> disparity0 (exact) ----------------/                           <output>/disparity/ground_truth_*.png, error_*.png
#                                              \-> save (io.disparity_writer) <output>/disparity/*.pfm|png
#
# Nothing here reads the shared data folder: this runs anywhere.
# Measured, bad > 1 px over all 76800 pixels (the 47 left columns no disparity reaches and the
# occlusions beside the post count as bad): BM 30.7 %, SGBM (synthetic-sgbm.yaml) 22.6 %, graph
# cuts (synthetic-gc.yaml) 4.35 % at its defaults (4.96 % with Potts; 11.3 % with issue 5's Birchfield-Tomasi
# energy); mean absolute error 0.38 / 0.47 px (BM / SGBM) over the pixels each gives a disparity
# (GC gives one everywhere, the left columns included).
# Variants: synthetic-sgbm.yaml (StereoSGBM). Graph cuts: a file `extends: synthetic-base.yaml`
# whose match node has `stage: stereo.gc`, as gc.yaml does for base.yaml.
# Run: build/bin/visionpipe run pipelines/measurement/synthetic-base.yaml --output out/synthetic-bm
# The working-distance check: the post at 0.92 m is the nearest surface; the matcher declares it
# (working_distance_m, baseline_m, horizontal_fov_deg, image_width_px), so `visionpipe validate`
# warns if num_disparities is lowered below what 0.92 m needs (f B / Z = 32.6 px).
name: measurement-synthetic-bm
description: >
  StereoBM on a synthetic 320x240 grey pair rendered by sim.scene, scored against the scene's exact
  disparity (bad-pixel percentages, mean absolute error, density); disparity, ground truth and
  error images saved.
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/measurement_pair.yaml}

  - id: match
    stage: stereo.bm
    params:
      num_disparities: 48
      block_size: 11
      working_distance_m: 0.92
      baseline_m: 0.1
      horizontal_fov_deg: 56.145
      image_width_px: 320
    inputs: {left: scene.image.0, right: scene.image.1}

  - id: score
    stage: eval.disparity
    params: {images: both, directory: disparity}
    inputs: {disparity: match.disparity, ground_truth: scene.disparity.0}

  - id: save
    stage: io.disparity_writer
    params: {directory: disparity, format: both}
    inputs: {disparity: match.disparity}

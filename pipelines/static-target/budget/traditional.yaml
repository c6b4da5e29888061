# The static-target TRADITIONAL method (../traditional.yaml) with the imaging and calibration error
# models in its path, all neutral by default, for `visionpipe sweep` (see README.md beside this
# file for the sweeps and their figures):
#
#   scene ─ imaging (blur, noise per camera) ─ rectify ─ ... (as ../traditional.yaml)
#   scene ─ true_calibration ─ calibration_error (calib.perturb) ─┘ rectify.calibration
#
# The images always come from the true cameras; only what the pipeline believes about them
# (calibration_error's output) is wrong. The scene is static_target_budget.yaml: the ball can be
# moved from 0.5 m to 3 m (scene.offset_m) with nothing behind it but the wall at 4 m.
name: budget-traditional
description: >
  The traditional method (whole-image SGBM, median disparity in the Hough circle) behind blur, noise
  and calibration-error stages, for error-budget sweeps.
extends: ../traditional.yaml
nodes:
  - id: scene
    params: {scene: ../../../share/scenes/static_target_budget.yaml, offset_object: ball}

  - id: imaging
    subgraph: imaging_errors.yaml
    inputs: {left: scene.image.0, right: scene.image.1}

  - id: true_calibration
    stage: geometry.stereo_calibration
    params: {calibration: ../static_target_calibration.yaml}
    inputs: {left: scene.image.0, right: scene.image.1}

  - id: calibration_error
    stage: calib.perturb
    inputs: {geometry: true_calibration.geometry}

  - id: rectify
    params: {calibration: ""}   # from calibration_error
    inputs: {left: imaging.left, right: imaging.right, calibration: calibration_error.geometry}

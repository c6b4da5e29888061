# The static-target PIXEL-OFFSET method (../pixel-offset.yaml: circles in ROIs of the unrectified
# images, least squares from the two projection matrices) with the error models of
# traditional.yaml beside this file: the detections see the blurred, noisy images, the
# triangulation the perturbed calibration.
name: budget-pixel-offset
description: >
  The pixel-offset method (Hough circles in ROIs, least-squares triangulation) behind blur, noise
  and calibration-error stages, for error-budget sweeps.
extends: ../pixel-offset.yaml
nodes:
  - id: scene
    params: {scene: ../../../share/scenes/static_target_budget.yaml, offset_object: ball}

  - id: imaging
    subgraph: imaging_errors.yaml
    inputs: {left: scene.image.0, right: scene.image.1}

  - id: calibration_error
    stage: calib.perturb
    inputs: {geometry: calibration.geometry}

  - id: locate
    inputs: {image: imaging.left}
  - id: locate_right
    inputs: {image: imaging.right}
  - id: roi_left
    inputs: {image: imaging.left}
  - id: roi_right
    inputs: {image: imaging.right}
  - id: circle_left
    inputs: {image: imaging.left}
  - id: circle_right
    inputs: {image: imaging.right}
  - id: triangulate
    inputs: {geometry: calibration_error.geometry}

# The static-target ROI method (../roi.yaml: SGBM only in a 600 x 400 window around the ball)
# with the error models of traditional.yaml beside this file.
name: budget-roi
description: >
  The ROI method (SGBM in a 600 x 400 window around the coarse Hough circle) behind blur, noise and
  calibration-error stages, for error-budget sweeps.
extends: traditional.yaml
nodes:
  - id: roi
    stage: detect.roi
    params: {mode: detection, margin: 0, size_px: [600, 400]}
    inputs: {image: rectify.left, detections: locate.detections}

  - id: match
    inputs: {roi: roi.roi}

# Static target by GENERAL (non-rectified) two-view triangulation (binocular measurement paper's
# closed form from R, T and the focal lengths): the pixel-offset graph with its least-squares node
# swapped for geometry.triangulate_general, which takes the two circle centres in full-image pixels
# of the unrectified cameras. Compare with pixel-offset.yaml on the same frames.
# Run: visionpipe run pipelines/static-target/general.yaml --output out/general
name: static-target-general
description: >
  Hough circle inside ROIs of both images (full-image pixels), closed-form two-view triangulation of
  the non-rectified pair from R, T and focal lengths.
extends: pixel-offset.yaml
# Removed and declared again: a replaced node keeps its inherited inputs, and this stage has no
# left_roi/right_roi inputs.
remove: [triangulate]
nodes:
  - id: circle_left
    params: {coordinates: image}
  - id: circle_right
    params: {coordinates: image}
  - id: triangulate
    stage: geometry.triangulate_general
    inputs:
      left: circle_left.detections
      right: circle_right.detections
      geometry: calibration.geometry

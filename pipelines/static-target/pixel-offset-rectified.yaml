# pixel-offset.yaml on RECTIFIED images, as the static-target paper's processing flow has it
# (stereo correction first): the same detection and least squares, with the rectified P1, P2 of
# stereo.rectify (projection: rectified, which also rejects centres more than 4 rows apart). Costs
# the remapping of both full images every frame; compare the two with
# build/bin/visionpipe_static_target_bench.
#
# Run: visionpipe run pipelines/static-target/pixel-offset-rectified.yaml --output out/pixel-offset-rectified
name: static-target-pixel-offset-rectified
description: >
  pixel-offset.yaml on images rectified by stereo.rectify, triangulated with the rectified
  projection matrices.
extends: pixel-offset.yaml
remove: [calibration]
nodes:
  - id: rectify
    stage: stereo.rectify
    params: {calibration: static_target_calibration.yaml, alpha: 0}
    inputs: {left: scene.image.0, right: scene.image.1}

  - id: locate
    inputs: {image: rectify.left}
  - id: locate_right
    inputs: {image: rectify.right}
  - id: roi_left
    inputs: {image: rectify.left}
  - id: roi_right
    inputs: {image: rectify.right}
  - id: circle_left
    inputs: {image: rectify.left}
  - id: circle_right
    inputs: {image: rectify.right}
  - id: triangulate
    params: {projection: rectified, max_row_difference_px: 4}
    inputs: {geometry: rectify.geometry}

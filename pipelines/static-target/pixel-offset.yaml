# Static-target localisation by PIXEL-COORDINATE OFFSET (static-target paper, section III.B.2): no
# stereo matching at all. The ball is found coarsely in both images, an ROI is cut around it in
# each, the circle is detected inside each ROI (ROI-local pixels, sub-pixel edge fit), the ROIs'
# top-left corners (the pixel offsets Δu, Δv) are added back, and the 3-D point solves the paper's
# 4x3 least-squares system X = (MᵀM)⁻¹MᵀN from the two cameras' 3x4 projection matrices
# (eqs. 18-23).
#
# The least squares needs projection matrices, not rectified images: M1 = K1[I|0], M2 = K2[R|T]
# of the calibrated cameras, with the two centres undistorted (projection: original). So this
# graph resamples no image — it skips the traditional method's rectification, which would cost more
# than everything else here. pixel-offset-rectified.yaml is the same method on rectified images.
#
#   scene ─┬─ image0 ─ locate (coarse) ─ roi_left ── circle_left ──┐
#          ├─ image1 ─ locate_right ──── roi_right ─ circle_right ─┴─ triangulate (+ offsets, LSQ) ─ ...
#          └─ calibration (the calibration file as stereo.geometry) ──┘
#
# Run: visionpipe run pipelines/static-target/pixel-offset.yaml --output out/pixel-offset
name: static-target-pixel-offset
description: >
  Hough circle inside ROIs of both images, ROI offsets added back, least-squares triangulation from
  the two projection matrices (the static-target paper's pixel-offset method), without rectifying.
extends: traditional.yaml
remove: [rectify, gray_left, gray_right, match, triangulate]
nodes:
  - id: calibration
    stage: geometry.stereo_calibration
    params: {calibration: static_target_calibration.yaml}
    inputs: {left: scene.image.0, right: scene.image.1}

  # Only the coarse position is needed from the whole-image search; the ROI search refines.
  - id: locate
    params: {refine: none}
    inputs: {image: scene.image.0}

  - id: locate_right
    stage: detect.hough_circle
    params:
      channel: saturation
      downscale: 4
      min_radius_px: 70
      max_radius_px: 130
      min_dist_px: 200
      canny_threshold: 100
      accumulator_threshold: 20
      blur: gaussian
      blur_kernel_px: 5
      max_circles: 1
      refine: none
    inputs: {image: scene.image.1}

  # A window 40 % of the ball's size bigger on every side: room for the coarse search's error.
  - id: roi_left
    stage: detect.roi
    params: {mode: detection, margin: 40, margin_unit: pct}
    inputs: {image: scene.image.0, detections: locate.detections}

  - id: roi_right
    stage: detect.roi
    params: {mode: detection, margin: 40, margin_unit: pct}
    inputs: {image: scene.image.1, detections: locate_right.detections}

  # Full-resolution Hough inside each ROI, centres refined on the edge, in ROI-local pixels.
  - id: circle_left
    stage: detect.hough_circle
    params: &fine_circle
      channel: saturation
      min_radius_px: 70
      max_radius_px: 130
      min_dist_px: 200
      canny_threshold: 100
      accumulator_threshold: 30
      blur: gaussian
      blur_kernel_px: 5
      max_circles: 1
      refine: edge_fit
      refine_band_px: 5
      coordinates: roi
    inputs: {image: scene.image.0, roi: roi_left.roi}

  - id: circle_right
    stage: detect.hough_circle
    params: *fine_circle
    inputs: {image: scene.image.1, roi: roi_right.roi}

  # The ball is a 40 mm sphere: correct the perspective shift of its image centres (0.57 mm in Z).
  - id: triangulate
    stage: geometry.triangulate_pixel_offset
    params: {projection: original, sphere_radius_m: 0.020}
    inputs:
      left: circle_left.detections
      right: circle_right.detections
      left_roi: roi_left.roi
      right_roi: roi_right.roi
      geometry: calibration.geometry

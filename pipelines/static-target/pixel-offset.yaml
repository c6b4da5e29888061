# Static-target localisation by PIXEL-COORDINATE OFFSET (static-target paper, section III.B.2): no
# stereo matching at all. The ball is found coarsely in both rectified images, an ROI is cut around
# it in each, the circle is detected inside each ROI (ROI-local pixels, sub-pixel edge fit), the
# ROIs' top-left corners (the pixel offsets Δu, Δv) are added back, and the 3-D point solves the
# paper's 4x3 least-squares system X = (MᵀM)⁻¹MᵀN from P1 and P2 (eqs. 18-23).
#
#   rectify ─┬─ locate (left, coarse) ── roi_left ── circle_left ──┐
#            └─ locate_right (coarse) ── roi_right ── circle_right ─┴─ triangulate (+ offsets, LSQ) ─ ...
#
# Run: visionpipe run pipelines/static-target/pixel-offset.yaml --output out/pixel-offset
name: static-target-pixel-offset
description: >
  Hough circle inside ROIs of both rectified images, ROI offsets added back, least-squares
  triangulation from the two projection matrices (the static-target paper's pixel-offset method).
extends: traditional.yaml
remove: [gray_left, gray_right, match, triangulate]
nodes:
  # Only the coarse position is needed from the whole-image search; the ROI search refines.
  - id: locate
    params: {refine: none}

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
    inputs: {image: rectify.right}

  # A window 40 % of the ball's size bigger on every side: room for the coarse search's error.
  - id: roi_left
    stage: detect.roi
    params: {mode: detection, margin: 40, margin_unit: pct}
    inputs: {image: rectify.left, detections: locate.detections}

  - id: roi_right
    stage: detect.roi
    params: {mode: detection, margin: 40, margin_unit: pct}
    inputs: {image: rectify.right, detections: locate_right.detections}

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
    inputs: {image: rectify.left, roi: roi_left.roi}

  - id: circle_right
    stage: detect.hough_circle
    params: *fine_circle
    inputs: {image: rectify.right, roi: roi_right.roi}

  - id: triangulate
    stage: geometry.triangulate_pixel_offset
    # The ball is a 40 mm sphere: correct the perspective shift of its image centres (0.57 mm in Z).
    params: {projection: rectified, max_row_difference_px: 4, sphere_radius_m: 0.020}
    inputs:
      left: circle_left.detections
      right: circle_right.detections
      left_roi: roi_left.roi
      right_roi: roi_right.roi
      geometry: rectify.geometry

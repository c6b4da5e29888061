# Static-target localisation by REGION-OF-INTEREST MATCHING (static-target paper, section
# III.B.1): traditional.yaml, but SGBM matches only a 600 x 400 window around the ball (the
# paper's w = 600, h = 400) instead of the whole image. stereo.sgbm crops both images to the ROI
# widened by the disparity range, so the matching cost shrinks with the window's area; the
# disparity map outside the ROI is invalid.
#
#   ... locate ── roi (600 x 400 around the ball) ── match.roi ...   (the rest as traditional.yaml)
#
# Run: visionpipe run pipelines/static-target/roi.yaml --output out/roi
name: static-target-roi
description: >
  traditional.yaml with SGBM restricted to a 600 x 400 ROI around the coarse Hough detection
  (the static-target paper's ROI-matching localisation method).
extends: traditional.yaml
nodes:
  - id: roi
    stage: detect.roi
    params: {mode: detection, margin: 0, size_px: [600, 400]}
    inputs: {image: rectify.left, detections: locate.detections}

  - id: match
    inputs: {roi: roi.roi}

# Static-target localisation, the TRADITIONAL method (static-target paper, section III.A): rectify
# the pair, match the whole images with SGBM, find the ball, and triangulate the median disparity
# inside it (X = B·x/d, Y = B·y/d, Z = B·f/d, eq. 14).
#
#   scene ─┬─ rectify ─┬─ gray_left ──┬─ match (SGBM, whole image) ─┐
#          │           ├─ gray_right ─┘                             ├─ triangulate ─┬─ to_camera ─ evaluate ── errors.csv
#          │           └─ locate (Hough, left image shrunk 4x) ─────┘               └─ positions.csv
#          └─ positions.0 (ground truth, left camera frame) ────────────────────────────────────┘
#
# Source: the synthetic scenario share/scenes/static_target.yaml (a 40 mm ball at 10 positions,
# 700 mm in front of a 100 mm-baseline pair, 2448 x 2048, a cup behind it). For real cameras or
# recorded images, replace the `scene` node by two image sources (io.image_sequence / a camera
# stage) feeding rectify.left / rectify.right, point rectify.calibration at your calibration file,
# and drop `evaluate`/`errors` (or feed them your ground truth).
#
# Run: visionpipe run pipelines/static-target/traditional.yaml --output out/traditional
# roi.yaml and pixel-offset.yaml extend this file.
name: static-target-traditional
description: >
  Whole-image SGBM on the rectified pair, Hough circle for the target region, median disparity in
  the region triangulated (the static-target paper's traditional localisation method).
# The triangulated points are in the left RECTIFIED frame (stereo.rectify's `frame`), the truth in
# the left camera's. They differ by the rectification rotation R1, which is the identity for this
# calibration (parallel cameras, R = I, T along x): the tree says so, and to_camera moves the
# points, so that eval.position compares like with like. A calibration with R != I needs R1 here.
frames:
  - {child: left_rectified, parent: left}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/static_target.yaml}

  - id: rectify
    stage: stereo.rectify
    params: {calibration: static_target_calibration.yaml, alpha: 0}
    inputs: {left: scene.image.0, right: scene.image.1}

  # Where the ball is: a coarse Hough search on the left image shrunk 4x (radii 70..130 px at full
  # size: the ball from about 0.55 m to 1 m), in the HSV saturation: the orange ball has the grey
  # level of the grey wall behind it, but not its saturation.
  - id: locate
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
      refine: edge_fit      # the region's centre to a fraction of a pixel (X = B·x/d, Y = B·y/d)
      refine_band_px: 8     # a 4x-shrunk search is a few pixels off
    inputs: {image: rectify.left}

  - id: gray_left
    stage: image.convert
    params: {to: gray}
    inputs: {image: rectify.left}

  - id: gray_right
    stage: image.convert
    params: {to: gray}
    inputs: {image: rectify.right}

  # Disparities 320..575 px: depths 0.60..1.09 m, the working volume around the 0.7 m target.
  - id: match
    stage: stereo.sgbm
    params:
      min_disparity: 320
      num_disparities: 256
      block_size: 5
      p1: 200
      p2: 800
      uniqueness_ratio: 10
      mode: sgbm
    inputs: {left: gray_left.image, right: gray_right.image}

  - id: triangulate
    stage: geometry.triangulate_disparity
    params: {statistic: median, region: ellipse, region_scale: 0.8}
    inputs: {disparity: match.disparity, detections: locate.detections, geometry: rectify.geometry}

  - id: to_camera
    stage: geometry.transform
    params: {target_frame: left}
    inputs: {points: triangulate.points}

  # The ball is target 0 of the scene (the cup, target 1, is clutter here).
  - id: evaluate
    stage: eval.position
    params: {truth_ids: [0]}
    inputs: {estimate: to_camera.points, truth: scene.positions.0}

  - id: errors
    stage: io.metrics_writer
    params: {path: errors.csv}
    inputs: {metrics: evaluate.metrics}

  - id: positions
    stage: io.positions_writer
    params: {path: positions.csv, unit: mm}
    inputs: {points: triangulate.points}

# One stereo pair's work, as a subgraph (see README "Subgraphs"): the pair undistorted and
# rectified with its calibration (stereo.rectify; in air the rig's cameras are distortion-free
# pinholes and the pair is parallel, so this is a resampling at the same pixels; under water the
# calibration is the flat port's, share/rigs/panoramic_pair_underwater.yaml; with fisheye lenses
# the calibration's camera_model is fisheye and the views are rectified through cv::fisheye to
# rectified_focal_px, positions-fisheye.yaml), SGBM disparity in the target's region (the box grown by 25 %), the
# target's box moved into the rectified left image (stereo.rectify_detections), the target's 3-D
# position from the disparities inside its box (in the pair's left rectified frame, `frame`: the
# left camera's, pair0_left, ...), that position moved into the robot's body frame through the
# frame tree (geometry.transform; the pipeline's `frames:` block says where each pair sits on the
# body), and its error against the scene's truth in the body frame. pairs.yaml makes one instance
# per pair.
# The boxes come from sim.scene's ground truth (a perfect detector): this measures the geometry of
# each pair, not a detector.
name: panoramic-stereo-pair
description: rectification, SGBM, triangulation of the target and its error, for one pair
subgraph:
  inputs: [left, right, boxes, truth]
  params:
    calibration: null          # the pair's calibration file (calib.stereo_calibrate's layout)
    target: null               # the object id of the target this pair sees (sim.scene's ids)
    num_disparities: 32        # 1.25 m at f = 200 px, B = 0.1 m is 16 px; 32 leaves room to 0.63 m
    frame: null                # the frame the pair's points are in: its left camera's (the pair is
                               # parallel, R = I, so the left rectified frame is the left camera's)
    rectified_focal_px: 0      # stereo.rectify's: 0 = what its alpha gives (the pinholes' own 200 px);
                               # a fisheye pair sets it, 200 px keeps its 130 deg across 858 px
  outputs: {points: triangulate.points, points_body: to_body.points}
nodes:
  - id: rectify
    stage: stereo.rectify
    params: {calibration: $calibration, frame: $frame, rectified_focal_px: $rectified_focal_px}
    inputs: {left: input.left, right: input.right}

  # The boxes are the left camera's; the disparity is the rectified left view's. The targets are
  # spheres: their outline is the ellipse inscribed in the box.
  - id: boxes
    stage: stereo.rectify_detections
    params: {outline: ellipse}
    inputs: {detections: input.boxes, geometry: rectify.geometry}

  # Only the target's region is matched (the paper's "target region in the right view"): the box
  # grown by a quarter each side; stereo.sgbm adds the disparity range and roi_context around it.
  # No box this frame: nothing is matched and the pair gives no point.
  - id: roi
    stage: detect.roi
    params: {mode: detection, margin: 25, margin_unit: pct}
    inputs: {image: rectify.left, detections: boxes.detections}

  - id: match
    stage: stereo.sgbm
    params: {num_disparities: $num_disparities, block_size: 5}
    inputs: {left: rectify.left, right: rectify.right, roi: roi.roi}

  # The target is a 300 mm sphere: the median disparity of its visible surface, moved to its centre.
  - id: triangulate
    stage: geometry.triangulate_disparity
    params: {sphere_radius_m: 0.15, first_id: $target}
    inputs: {disparity: match.disparity, detections: boxes.detections, geometry: rectify.geometry}

  - id: to_body
    stage: geometry.transform
    params: {target_frame: body, source_frame: $frame}   # validate checks the tree joins them
    inputs: {points: triangulate.points}

  # Like with like: the truth is sim.scene's positions_body (frame "body").
  - id: evaluate
    stage: eval.position
    params: {truth_ids: [$target], log_each_frame: false}
    inputs: {estimate: to_body.points, truth: input.truth}

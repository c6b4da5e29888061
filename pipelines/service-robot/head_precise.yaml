# The service robot's precise localization, as a subgraph (README "Subgraphs"): the paper's head
# stereo chain (its section 2.3). The head pair's images are rectified (stereo.rectify; this scene's
# pair is parallel and undistorted, so the maps are the identity and the rectified frame is the left
# camera's, head_left), the plate's green mark is found by colour in the left view (detect.hsv, the
# settings of plate-mark-hsv.yaml), a region around it is matched by zero-mean NCC with the
# left-right check (stereo.ncc: the paper's NCC depth image, only where the mark is), the mark's
# position is the median disparity inside its box (geometry.triangulate_disparity, in head_left),
# and the head's pan/tilt encoders (geometry.head_transform, the paper's Eqs. 7-8, its 6 cm offset)
# move it into the robot's body frame through the frame tree (geometry.transform). The plate (white,
# detect.hsv) gives the object's angle about the body's vertical (geometry.object_angle: Canny
# lines of its region back-projected onto the horizontal plane through the mark, mod 90 deg).
# The pipeline using it declares the frames `head` (on `body`) and `head_left` (dynamic, on `head`).
name: service-robot-head-precise
description: head stereo of the service robot - rectify, colour mark, NCC in its region, triangulate, head transform to body
subgraph:
  inputs: [left, right, pan, tilt]
  params:
    calibration: ../../share/rigs/service_robot_head_pair.yaml
    mark_id: 9                 # the plate mark's object id (sim.scene's ids: share/scenes/service_robot.yaml)
    plate_id: 8                # the plate's
    num_disparities: 96        # f B / Z = 500 px * 0.12 m / Z: 96 px reaches down to Z = 0.63 m
  outputs: {points: triangulate.points, points_body: to_body.points, mark: mark.detections, plate: plate.detections,
            angle: angle.angle, left: rectify.left, geometry: rectify.geometry, head: head.transform}
nodes:
  - id: rectify
    stage: stereo.rectify
    params: {calibration: $calibration, frame: head_left}
    inputs: {left: input.left, right: input.right}

  - id: mark
    stage: detect.hsv
    params: {hue: [50, 75], saturation: [150, 255], value: [80, 255], open_kernel_px: 3, close_kernel_px: 3,
             min_area_px: 10, max_regions: 1, label: $mark_id, label_name: plate_mark}
    inputs: {image: rectify.left}

  # The region NCC matches: the mark's box and 24 px around it (its edges against the plate carry
  # the texture; the mark's inside is flat and left invalid by min_stddev).
  - id: region
    stage: detect.roi
    params: {mode: detection, margin: 24}
    inputs: {image: rectify.left, detections: mark.detections}

  # 17 x 17 windows: over 9 random starts (random-starts.yaml, seeds 21-29) the worst precise frame
  # of a run was 7.7 mm with 9 x 9, 5.9 mm with 13 x 13 and 4.7 mm with 17 x 17 (means 2.35, 2.04,
  # 2.00 mm): the larger window averages the sub-pixel bias of the parabola fit over more edge.
  - id: match
    stage: stereo.ncc
    params: {num_disparities: $num_disparities, block_size: 17}
    inputs: {left: rectify.left, right: rectify.right, roi: region.roi}

  - id: triangulate
    stage: geometry.triangulate_disparity
    params: {first_id: $mark_id, statistic: trimmed_mean, region: box, region_scale: 1.0, min_valid_fraction: 0.05}
    inputs: {disparity: match.disparity, detections: mark.detections, geometry: rectify.geometry}

  - id: head
    stage: geometry.head_transform
    params: {camera_frame: head_left, head_frame: head, offset_m: [-0.06, 0, 0]}
    inputs: {pan: input.pan, tilt: input.tilt}

  - id: to_body
    stage: geometry.transform
    params: {target_frame: body, source_frame: head_left}
    inputs: {points: triangulate.points, transforms: [head.transform]}

  # The plate itself (white, the brightest surface the head sees: the walls face the light at a
  # grazing angle) for its angle.
  - id: plate
    stage: detect.hsv
    params: {hue: [0, 179], saturation: [0, 40], value: [215, 255], open_kernel_px: 5, close_kernel_px: 5,
             min_area_px: 400, max_regions: 1, label: $plate_id, label_name: plate}
    inputs: {image: rectify.left}

  # The paper's object angle (Canny edges in the dilated plate region, long lines, their mean),
  # measured on the body's horizontal plane through the mark's point (the plate's rim is 1 mm below
  # the mark's centre), mod 90: the plate's edge direction in the robot frame.
  - id: angle
    stage: geometry.object_angle
    params: {calibration: $calibration, camera: left, camera_frame: head_left, target_frame: body,
             label: $plate_id, point_id: $mark_id, plane_offset_m: -0.001}
    inputs: {image: rectify.left, detections: plate.detections, points: triangulate.points, transforms: [head.transform]}

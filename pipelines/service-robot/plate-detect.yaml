# Service-robot paper, precise stage, the object (its section 2.3): the plate found twice in the
# left head camera, by colour and by shape, the two fused by the paper's Eq. 6, and the plate's
# angle from its edge lines.
#   plate_colour  detect.hsv: the plate's white top (saturation <= 40, value >= 200; the walls and
#                 the plate's shaded side are darker, the table and floor saturated)
#   plate_shape   detect.shape_match: generalized Hough (Guil) trained from
#                 share/templates/service_robot_plate.png (the plate seen from the parked robot),
#                 rotation -30..30 deg, scale 0.8..1.2; up to 3 matches
#   plate         detect.fuse_regions: a colour region is kept when a shape match's centre is
#                 within 15 px of its centre (the colour box is the top face, the shape box the
#                 whole plate with its side: their centres differ by a few pixels)
#   plate_angle   geometry.object_angle: Canny + HoughLinesP in the fused region grown by 6 px,
#                 segments back-projected onto the horizontal plane through the plate's mark
#                 (scene.positions.0 id 9, the renderer's: the triangulated mark of the precise
#                 chain replaces it), in the body frame through the frame tree; mod 90 deg
#   angle_error   eval.angle against the plate's true pose in the body (scene.target_pose_body.8)
# Measured over the shipped approach (50 frames; the robot parks at the table from frame 40): a
# colour region in every frame (the plate, from afar too); shape matches in 19 frames (22 matches:
# at the table in all 10 parked frames, elsewhere now and then on the table's edges); fused, 14
# regions kept and 36 colour regions dropped (no shape match within 15 px: the plate far away, in
# the template's other scale and view); the angle in those 14 frames: mean error 0.05 deg, max 0.29
# deg, RMSE 0.09 deg (the issue asks for 1 deg); the 36 frames without a fused region count as
# missed. About 0.33 s a frame for the shape match (Guil over 61 angles x 9 scales), the rest ~0.3 ms.
#
#   frames: head_left -> body (the head camera 30 deg down, static here; the head transform's
#   encoder stream gives it in head-transform.yaml)
#
#   build/bin/visionpipe run pipelines/service-robot/plate-detect.yaml --output out/service-robot/plate-detect
name: service-robot-plate-detect
description: >
  The plate on the table found by colour and by shape in the service robot's left head camera, the
  two fused (the paper's Eq. 6), and its angle in the robot frame from its edge lines, scored.
frames:
  - {child: head_left, parent: body, translation: [0.13, 0.06, 1.20], rpy_deg: [-120, 0, -90]}
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/service_robot.yaml}
  - id: plate_colour
    stage: detect.hsv
    params: {hue: [0, 179], saturation: [0, 40], value: [200, 255], min_area_px: 300, max_regions: 5,
             label: 8, label_name: plate}
    inputs: {image: scene.image.0}
  - id: plate_shape
    stage: detect.shape_match
    params: {template: ../../share/templates/service_robot_plate.png, min_angle_deg: -30, max_angle_deg: 30,
             min_scale: 0.8, max_scale: 1.2, max_matches: 3, label: 8, label_name: plate}
    inputs: {image: scene.image.0}
  - id: plate
    stage: detect.fuse_regions
    params: {epsilon_px: 15}
    inputs: {a: plate_colour.detections, b: plate_shape.detections}
  - id: plate_angle
    stage: geometry.object_angle
    params: {calibration: ../../share/scenes/service_robot.yaml, camera: head_left, camera_frame: head_left,
             target_frame: body, label: 8, point_id: 9, plane_offset_m: -0.001, dilate_px: 6}
    inputs: {image: scene.image.0, detections: plate.detections, points: scene.positions.0}
  - id: angle_error
    stage: eval.angle
    params: {period_deg: 90, frame: body}
    inputs: {estimate: plate_angle.angle, truth: scene.target_pose_body.8}

# An RGB-D camera as two cameras (the cooperative localisation paper's Softkinetic camera, Fig. 5):
# the colour camera rgb1 (640 x 480, f = 525 px) and, 25 mm to its right, the depth camera depth1
# (640 x 480, f = 570 px, Kinect-like), turned by 0.5 deg yaw and 0.3 deg pitch so that the
# registration's R is not the identity. Both 15 mm outside a 350 mm spherical robot's shell
# (0.19 m from its centre), looking along the body's +x. Poses are of each camera's view frame
# (x forward, y left, z up) in the body frame. Used by share/scenes/cooperative_two_robots.yaml
# (rig: {file: ...}), by the pipelines' frame trees (frames: [{rig: ..., parent: body}]) and by
# depth.at_detections (cameras: ...).
name: cooperative-rgbd
description: colour camera and depth camera of one robot's RGB-D sensor, 25 mm apart
rig:
  cameras:
    - name: rgb1
      intrinsics: {fx: 525, fy: 525, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [0.19, 0, 0]}
    - name: depth1
      intrinsics: {fx: 570, fy: 570, cx: 319.5, cy: 239.5, width: 640, height: 480}
      pose: {position: [0.19, -0.025, 0], pitch_deg: 0.3, yaw_deg: 0.5}

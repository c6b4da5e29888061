# Service-robot paper, precise localisation, first step: the plate's colour mark found by colour
# segmentation in the reference (right) image of the robot's head stereo pair, as the paper does
# before its shape matching and NCC stereo (section 3.2). coarse-hsv.yaml with the detector moved to
# camera 1 (head_right) and set to the green plate mark (RGB (20, 200, 40) = OpenCV hue 63, unlit).
# Measured against the renderer's box of the mark (boxes1, plate_mark), 50 frames: IoU >= 0.5 in 48,
# IoU mean 0.870 over those (min 0.536), box-centre error mean 0.44 px, max 0.71 px; no other region.
#
#   build/bin/visionpipe run pipelines/service-robot/plate-mark-hsv.yaml --output out/service-robot/plate-mark
name: service-robot-plate-mark-hsv
description: >
  Green plate mark found in HSV in the right head camera of the simulated service robot.
extends: coarse-hsv.yaml
nodes:
  - id: mark
    params: {hue: [50, 75], saturation: [150, 255], value: [80, 255], label: 9, label_name: plate_mark}
    inputs: {image: scene.image.1}
  - id: save_mask
    params: {directory: plate_mark_mask}

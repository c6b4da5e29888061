# Service-robot paper, coarse (global) localisation: the ceiling camera's image is segmented in HSV
# to find the colour mark on the robot's head; its centre gives the robot's position in the image
# (the paper then maps it to the floor with the ceiling camera's model). Here on the simulated
# scenario 4 (share/scenes/service_robot.yaml: ceiling camera = camera 2, head mark red
# RGB (230, 20, 20) = OpenCV hue 0, unlit). The paper thresholds hue and saturation; a red hue
# straddles 0 (shading, noise), hence [170, 10]. The mark is in the ceiling view in 38 of 50 frames.
# Measured against the renderer's own box of the mark (sim.scene boxes2, label head_mark): found in
# all 38 frames, none elsewhere, IoU mean 0.977 (min 0.873), box-centre error mean 0.22 px, max
# 0.71 px. There is no eval.detection node: boxes2 holds every rendered object (base, head, table,
# plate, ...), which it would count as missed.
#
#   scene (sim.scene) -> mark (detect.hsv on image2) -> save_mask (io.image_writer, every 10th frame)
#
#   build/bin/visionpipe run pipelines/service-robot/coarse-hsv.yaml --output out/service-robot/coarse-hsv
name: service-robot-coarse-hsv
description: >
  Head colour mark of the service robot found in HSV on the ceiling camera of the simulated
  scenario 4; the mark's mask saved every 10th frame.
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/service_robot.yaml}
  - id: mark
    stage: detect.hsv
    params: {hue: [170, 10], saturation: [150, 255], value: [100, 255], open_kernel_px: 3, close_kernel_px: 3,
             min_area_px: 10, max_regions: 1, label: 2, label_name: head_mark}
    inputs: {image: scene.image.2}
  - id: save_mask
    stage: io.image_writer
    params: {directory: head_mark_mask, every: 10}
    inputs: {image: mark.mask}

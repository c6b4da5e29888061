# detector-net.yaml with the robot found by colour instead (detect.hsv): the shell's bright,
# nearly unsaturated white-grey, opened and closed, regions scored by their area. The same
# held-back frames (camera 0 of share/scenes/panoramic_robot.yaml; under water with
# --var scene=../../share/scenes/panoramic_robot_underwater.yaml), for `visionpipe compare`
# beside the network and the HOG + CN SVM (detector-net.yaml's header has the command and the
# figures). The thresholds are tuned on the land look (the lit walls are the nearest colour);
# under water the veil turns the shell blue-green and they no longer fit, which is the point of
# the comparison: a colour box does not carry over to another look, a trained detector can.
extends: detector-net.yaml
name: panoramic-detector-hsv
description: >
  Colour thresholds (HSV) finding the target robot in camera 0 of the simulated panoramic rig;
  precision / recall / AP at IoU 0.5 against the rendered robot box, the network's frames.
nodes:
  - id: detector
    stage: detect.hsv
    params: {hue: [0, 179], saturation: [0, 30], value: [205, 255], open_kernel_px: 3, close_kernel_px: 7,
             min_area_px: 20, max_area_px: 20000, min_fill_ratio: 0.45, max_regions: 20, score: fill_ratio,
             label: 0, label_name: robot}

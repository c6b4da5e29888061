# detector-net.yaml with the robot found by colour instead (detect.hsv): the shell's faintly blue,
# nearly unsaturated grey (its side, away from the light above: value 75-130, saturation 5-30,
# hue 110-135 on land, 80 % of its pixels; 1.2 % of the background passes too, the walls'
# shadowed noise), opened and closed, regions of 100-5000 px filling half their box, scored by
# that fill. The thresholds were read off five of the held-back land frames (0-19), which favours
# HSV on land. The same held-back frames as the network (camera 0 of
# share/scenes/panoramic_robot_cam0.yaml; under water with
# --var scene=../../share/scenes/panoramic_robot_underwater_cam0.yaml), for `visionpipe compare`
# beside the network and the HOG + CN SVM (detector-net.yaml's header has the command and the
# figures). Under water the veil turns the shell blue-green (hue 95, saturation 105) and the
# thresholds no longer fit, which is the point of the comparison: a colour box does not carry
# over to another look, a trained detector can.
extends: detector-net.yaml
name: panoramic-detector-hsv
description: >
  Colour thresholds (HSV) finding the target robot in camera 0 of the simulated panoramic rig;
  precision / recall / AP at IoU 0.5 against the rendered robot box, the network's frames.
nodes:
  - id: detector
    stage: detect.hsv
    params: {hue: [110, 135], saturation: [5, 30], value: [75, 130], open_kernel_px: 3, close_kernel_px: 7,
             min_area_px: 100, max_area_px: 5000, min_fill_ratio: 0.5, max_regions: 20, score: fill_ratio,
             label: 0, label_name: robot}

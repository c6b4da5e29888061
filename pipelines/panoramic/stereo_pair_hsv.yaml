# stereo_pair_net.yaml with the target's box found by HSV colour thresholds in the pair's left
# camera (detect.hsv at detector-hsv.yaml's thresholds, the best region only) in place of the
# network: the detector swap of the paper's chain, for `visionpipe compare` (positions-hsv.yaml).
# The thresholds are the land look's; under water the robot's colour leaves them (detector-hsv.yaml:
# AP 0 under water), so this variant is for the land experiments.
name: panoramic-stereo-pair-hsv
description: stereo_pair_net.yaml with HSV colour thresholds in place of the detector network
extends: stereo_pair_net.yaml
subgraph: {}   # the base's inputs, params and outputs
nodes:
  - id: detect
    stage: detect.hsv
    params: {hue: [110, 135], saturation: [5, 30], value: [75, 130], open_kernel_px: 3, close_kernel_px: 7,
             min_area_px: 100, max_area_px: 5000, min_fill_ratio: 0.5, max_regions: 1, score: fill_ratio,
             label: 0, label_name: robot}

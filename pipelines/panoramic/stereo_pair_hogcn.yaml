# stereo_pair_net.yaml with the target's box found by the HOG + Colour Names linear SVM in the
# pair's left camera (hogcn.detect_svm with share/models/hogcn-panoramic.json at
# detector-hogcn.yaml's settings, the strongest window only) in place of the network: the detector
# swap of the paper's chain, for `visionpipe compare` (positions-hogcn.yaml). About 0.9 s a camera
# and frame (the sliding window over the pyramid of an 858x400 view).
# Score threshold 0.5, not detector-hogcn.yaml's -0.5 (which keeps every window for the
# precision-recall curve): at -0.5 the strongest window of a frame without the robot is a false
# box, and positions-hogcn gave 0.15 / 0.41 / 0.16 / 2.00 m per pair. 0.5 was chosen on this
# experiment's first 40 frames (pairs I and II: 20 of 20 found, none extra), so those two pairs'
# figures are not held out.
name: panoramic-stereo-pair-hogcn
description: stereo_pair_net.yaml with the HOG + Colour Names SVM in place of the detector network
extends: stereo_pair_net.yaml
subgraph: {}   # the base's inputs, params and outputs
nodes:
  - id: detect
    stage: hogcn.detect_svm
    params: {model: ../../share/models/hogcn-panoramic.json, features: hog+cn, window_px: 32, cell_px: 4,
             mode: sliding, min_object_px: 24, max_object_px: 96, scale_step: 1.1, stride_cells: 1,
             score_threshold: 0.5, nms_threshold: 0.3, max_detections: 1, label: 0}

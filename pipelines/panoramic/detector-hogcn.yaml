# detector-net.yaml with the HOG + Colour Names sliding-window SVM (hogcn.detect_svm) in place of
# the network: model share/models/hogcn-panoramic.json, trained by train-hogcn.yaml on the
# network's own training frames. The same held-back frames (camera 0 of
# share/scenes/panoramic_robot_cam0.yaml; under water with
# --var scene=../../share/scenes/panoramic_robot_underwater_cam0.yaml), for `visionpipe compare`
# (detector-net.yaml's header has the command and the figures). Windows of 24-96 px (the robot's
# box is about 40 px at 1.5 m on these frames), pyramid step 1.1, one cell (4 px of the 32 px window) apart.
extends: detector-net.yaml
name: panoramic-detector-hogcn
description: >
  The HOG + Colour Names sliding-window SVM finding the target robot in camera 0 of the simulated
  panoramic rig; precision / recall / AP at IoU 0.5 against the rendered robot box, the network's frames.
vars:
  hogcn_model: ../../share/models/hogcn-panoramic.json
nodes:
  - id: detector
    stage: hogcn.detect_svm
    params: {model: "${hogcn_model}", features: hog+cn, window_px: 32, cell_px: 4, mode: sliding,
             min_object_px: 24, max_object_px: 96, scale_step: 1.1, stride_cells: 1, score_threshold: -0.5, nms_threshold: 0.3,
             max_detections: 20, label: 0}

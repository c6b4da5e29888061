# Panoramic paper: the target robot detected by YOLOv3 (Darknet cfg + weights run by OpenCV DNN,
# detect.dnn) in camera 0 (pair 0, left) of the simulated eight-camera rig
# (share/scenes/panoramic_robot.yaml: a 300 mm sphere robot 1.5 m away in frames 0-19, then
# passing in front of pair 0 again while circling), scored in frames mode against the renderer's
# box of the robot (any class counts: match_labels false).
#
# This is the bring-your-own-YOLOv3 variant. The network visionpipe trains itself for this robot
# ships and runs in detector-net.yaml (share/models/panoramic-robot-net.onnx, trained by
# share/training/train_detector.py). The paper's YOLOv3 is NOT shipped and cannot be downloaded by
# the build: it was trained on the paper's own robots and is not published; put a trained Darknet
# YOLOv3 (or tiny) network at
#   share/models/yolov3.cfg, share/models/yolov3.weights, share/models/yolov3.names
# or point the pipeline at yours:
#   --set detector.model=PATH.cfg --set detector.weights=PATH.weights --set detector.names=PATH.names
# (an ONNX YOLOv5-style export: --set detector.model=PATH.onnx --set detector.weights= ; 640x640
# letterboxed for YOLOv5: --set detector.input_width=640 --set detector.input_height=640
# --set detector.resize=letterbox --set detector.pad_value=114).
# The public COCO YOLOv3 (github.com/pjreddie/darknet cfg/yolov3.cfg, data/coco.names, and
# pjreddie.com/media/files/yolov3.weights, 248 MB) loads and runs here too, but knows no robot class.
# Without the files, validate reports each missing one (node 'detector', key 'model': '...' does not
# exist); `visionpipe validate --no-file-checks` checks the rest of the pipeline.
#
#   scene (sim.scene) -> detector (detect.dnn on image0) -> evaluate (eval.detection vs boxes0)
#
#   build/bin/visionpipe run pipelines/panoramic/detector-yolo.yaml --output out/panoramic/yolo
name: panoramic-detector-yolo
description: >
  YOLOv3 (OpenCV DNN) detection of the target robot in camera 0 of the simulated panoramic rig;
  precision / recall / AP at IoU 0.5 against the rendered robot box.
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot.yaml}
  - id: detector
    stage: detect.dnn
    params:
      model: ../../share/models/yolov3.cfg
      weights: ../../share/models/yolov3.weights
      names: ../../share/models/yolov3.names
      input_width: 416
      input_height: 416
      scale: 0.00392156862745098
      swap_rb: true
      resize: stretch
      score_threshold: 0.5
      nms_threshold: 0.4
      nms_per_class: false
      max_detections: 20
    inputs: {image: scene.image.0}
  - id: evaluate
    stage: eval.detection
    params: {mode: frames, iou: 0.5}
    inputs: {detections: detector.detections, truth: scene.boxes.0}

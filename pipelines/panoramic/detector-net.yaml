# Panoramic paper: the target robot detected by the detector network visionpipe trains itself
# (share/training/train_detector.py: a small single-class YOLO-style CNN, 448x208 letterboxed,
# exported to ONNX with its decoding inside, run by OpenCV DNN through detect.dnn) in camera 0
# (pair 0, left) of the simulated eight-camera rig, scored against the renderer's box of the robot
# (eval.detection, frames mode, AP at IoU 0.5).
# The frames are held back: share/scenes/panoramic_robot_cam0.yaml (panoramic_robot.yaml's camera 0
# alone, the same pixels, eight times faster to render; robot positions drawn with seeds 1-4,
# 1.5 m in front of each pair, then circling the rig at 1.5 m; frames 0-19 and parts of the circling
# show it to camera 0, the other frames are empty ones where any box is a false positive), never a
# training position (detector-training-data.yaml: seeds 11-14, 21-24, 31-34, 41-44, 51-54). Under water:
#   --var scene=../../share/scenes/panoramic_robot_underwater_cam0.yaml
# The model, its names file and its training record ship in share/models/ (panoramic-robot-net.*,
# share/models/README.md); another one: --var detector_model=PATH.onnx.
# Variants on the same frames, for `visionpipe compare`: detector-hogcn.yaml (the HOG + Colour Names
# SVM, trained on the robot's training frames) and detector-hsv.yaml (colour thresholds):
#   build/bin/visionpipe compare pipelines/panoramic/detector-net.yaml \
#       pipelines/panoramic/detector-hogcn.yaml pipelines/panoramic/detector-hsv.yaml --report out/panoramic/detectors
# (add --var scene=../../share/scenes/panoramic_robot_underwater_cam0.yaml for the underwater look).
#
# Measured on the held-back frames (AP at IoU 0.5, eval.detection; the network at score >= 0.05):
# the robot's looks, 160 frames and 50 robot boxes each; the amphibious run's camera 0
# (--var scene=../../share/scenes/panoramic_amphibious_cam0.yaml: 160 frames, target 0 in each,
# 70 of them in the air) and the formation's robot 0 (panoramic_formation_cam0.yaml, 40 frames).
# The network is the one retrained on all four (share/models/README.md); HOG + CN is trained on
# the robot's frames only (train-hogcn.yaml).
#                          land AP   underwater AP   amphibious AP   formation AP   mean IoU (land)
#   network (this file)    100.00 %    100.00 %         99.32 %        100.00 %         0.853
#   HOG + CN SVM            99.38 %     97.50 %         86.18 %        100.00 %         0.758
#   HSV thresholds          92.00 %      0.00 %         43.75 %        100.00 %         0.769
#   first network           100.00 %    99.96 %         51.15 %        100.00 %         0.828
# ("first network": the one trained on the robot scenes alone.) At score 0.05 the network has 3
# false positives on land (precision 94.3 %), none under water, 1 on the amphibious frames (one of
# the 160 targets missed: precision and recall 99.4 %, mean IoU 0.790) and 4 on the formation's
# (precision 90.9 %, mean IoU 0.868); the SVM at score -0.5 keeps thousands of windows (AP ranks
# them; precision 2.5-9 %); HSV misses 4 of the 50 robots on land and every target under water
# (its thresholds were read off land frames: on the amphibious run it finds 70 of the 160, as
# many as the frames in the air).
# The training script's own AP on the same frames is the same (100.00 / 100.00 / 99.32 %; 100.00 %
# on the formation's robots 0 and 1 together): OpenCV runs the exported graph as PyTorch did.
# Bounds: tests/pipelines/detect/detect_pipelines_test.cpp. Time per 858x400 frame (the detector
# stage's mean, one thread, on the loaded 2-core machine; the first network, the same graph and
# size): network 8.4 ms, HOG + CN 888 ms, HSV 19 ms.
# Times depend on the machine's load: in the `compare` above, run beside a compile, the stages'
# median per frame was 22.8 ms (network), 1104 ms (HOG + CN), 23.2 ms (HSV). The benchmark
# (tests/bench/detect_dnn_bench.cpp) times the network against OpenCV called directly on an
# 858x400 frame: BM_PanoramicNetStage 8.53 ms, BM_PanoramicNetDirect 8.37 ms (ratio 1.02).
#
#   scene (sim.scene) -> detector (detect.dnn on image.0) -> evaluate (eval.detection vs boxes.0)
#
#   build/bin/visionpipe run pipelines/panoramic/detector-net.yaml --output out/panoramic/net
name: panoramic-detector-net
description: >
  The trained detector network (ONNX, OpenCV DNN) finding the target robot in camera 0 of the
  simulated panoramic rig; precision / recall / AP at IoU 0.5 against the rendered robot box.
vars:
  scene: ../../share/scenes/panoramic_robot_cam0.yaml
  detector_model: ../../share/models/panoramic-robot-net.onnx
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: "${scene}"}
  - id: detector
    stage: detect.dnn
    params:
      model: "${detector_model}"
      names: ../../share/models/panoramic-robot-net.names
      input_width: 448
      input_height: 208
      scale: 0.00392156862745098
      swap_rb: true
      resize: letterbox
      pad_value: 127
      decoding: yolo_raw
      score_threshold: 0.05
      nms_threshold: 0.4
      nms_per_class: false
      max_detections: 20
    inputs: {image: scene.image.0}
  - id: evaluate
    stage: eval.detection
    params: {mode: frames, iou: 0.5}
    inputs: {detections: detector.detections, truth: scene.boxes.0}

# The detector network visionpipe trains itself (share/training/train_detector.py, the same script
# and network as pipelines/panoramic/detector-net.yaml's robot detector), trained on the 341 real
# RoboCup training frames and run by detect.dnn (OpenCV DNN) on the 114 held-back real 608x800
# frames (109 balls) that pipelines/cooperative/ball-frames-detector-*.yaml (HOG, HOG + CN) and
# ball-hsv.yaml score: the same io.labelled_images split (split_fraction 0.25, split_seed 1), so
# the figures compare. The training frames are pipelines/detect/ball-net-data.yaml's.
# The model ships in share/models/robocup-ball-net.* (its training record: .json); another one:
# --var detector_model=PATH.onnx.
#
# Input: the whole frame at its own size (608x800, no resizing: factor 1): the balls are small
# (max side 6.5-198 px, median 22 px in the training part) and downscaling would put the smallest
# under half a 16 px cell. Anchor 24 px (the box size regressed as a log factor from it).
#
# Box conventions: io.labelled_images reads the YOLO labels with the origin at the top-left pixel's
# edge, detect.dnn reports boxes with it at the pixel's centre (README, "Not yet"). Here that does
# not move the figure: the network learnt the label numbers as they are (the training script reads
# the same label files, and maps them into the input through detect.dnn's own inverse mapping), so
# detect.dnn gives back boxes in the numbers of the labels eval.detection compares them with.
#
#   frames (io.labelled_images, split_part test) -> detector (detect.dnn, onnx)
#                                                 -> evaluate (eval.detection, frames, iou 0.5)
#
#   build/bin/visionpipe run pipelines/detect/ball-net.yaml --output out/detect/ball-net
#   (all 455 labelled frames, training ones included: add --set frames.split_part=all)
# Measured on the 114 held-back frames (109 balls; eval.detection, frames mode, IoU 0.5; the other
# detectors' figures from their pipelines, the same frames):
#                                  AP        recall    precision   time per frame
#   network (this file)         85.54 %    90.83 %     45.83 %     162 ms (forward 143 ms)
#     at score_threshold 0.5    74.49 %    77.06 %     86.60 %
#   HOG + CN SVM (3 mining)     59.97 %    66.97 %     25.17 %     ~0.5 s
#   HOG SVM                     34.16 %    40.37 %     12.61 %     ~0.5 s
#   HSV thresholds              16.0 %     38.5 %       6.6 %
# (score 0.05, at most 10 boxes a frame: 99 balls found, 117 false positives; mean IoU 0.730.)
# The training script's own AP on the same frames: 85.96 % (score >= 0.01, no cap per frame).
# Time: detect.dnn's mean per 608x800 frame, one thread, with the machine at load average ~14
# (three other builds): not a benchmark figure. Bounds: tests/pipelines/detect/detect_pipelines_test.cpp.
name: detect-ball-net
description: >
  The trained detector network (ONNX, OpenCV DNN) finding the RoboCup ball; precision / recall /
  AP at IoU 0.5 on 25 % held-back real frames.
vars:
  detector_model: ../../share/models/robocup-ball-net.onnx
nodes:
  - id: frames
    stage: io.labelled_images
    params:
      frames: ${data}/detect/robocup_msl_ball/images
      recursive: true
      names: ${data}/detect/robocup_msl_ball/obj.names
      classes: [0]
      missing_labels: skip
      split_fraction: 0.25
      split_seed: 1
      split_part: test
  - id: detector
    stage: detect.dnn
    params:
      model: "${detector_model}"
      names: ../../share/models/robocup-ball-net.names
      input_width: 608
      input_height: 800
      scale: 0.00392156862745098
      swap_rb: true
      resize: letterbox
      pad_value: 127
      decoding: yolo_raw
      score_threshold: 0.05
      nms_threshold: 0.4
      nms_per_class: false
      max_detections: 10
    inputs: {image: frames.image}
  - id: evaluate
    stage: eval.detection
    params: {mode: frames, iou: 0.5}
    inputs: {detections: detector.detections, truth: frames.truth}

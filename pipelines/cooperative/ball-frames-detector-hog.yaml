# Precision, recall and VOC average precision at IoU 0.5 of the HOG-only sliding-window ball
# detector on the 114 held-back RoboCup frames (see ball-frames-train-hog.yaml for the set, the
# split and the training). The pyramid starts at 12 px objects (balls in the set: median 16.6 px,
# 5 % below about 8 px, which are then missed).
#
#   frames (io.labelled_images, split_part test) -> detect (hogcn.detect_svm, sliding)
#                                                 -> evaluate (eval.detection, frames, iou 0.5)
#
#   build/bin/visionpipe run pipelines/cooperative/ball-frames-detector-hog.yaml --output out/cooperative/ball-frames-hog
# Measured (109 balls, models of the training pipelines with 3 mining rounds): HOG AP 34.16 %,
# recall 40.37 %, precision 12.61 %; HOG + CN AP 59.97 %, recall 66.97 %, precision 25.17 % (up to
# 10 detections per frame at threshold -0.5); ~0.5 s/frame. Training takes ~8-19 min (loaded machine).
name: cooperative-ball-frames-detector-hog
description: >
  Precision / recall / AP at IoU 0.5 of the HOG-only ball detector on 25 % held-back real frames.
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
  - id: detect
    stage: hogcn.detect_svm
    params: {model: ../../out/cooperative/hog-ball-frames.json, features: hog, window_px: 32, cell_px: 4,
             mode: sliding, min_object_px: 12, max_object_px: 128, scale_step: 1.2, stride_cells: 1,
             score_threshold: -0.5, nms_threshold: 0.3, max_detections: 10}
    inputs: {image: frames.image}
  - id: evaluate
    stage: eval.detection
    params: {mode: frames, iou: 0.5}
    inputs: {detections: detect.detections, truth: frames.truth}

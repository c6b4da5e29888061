# Precision, recall and VOC average precision at IoU 0.5 of the HOG-only sliding-window robot
# detector (frames-train-hog.yaml) on 60 synthetic test frames of another seed (2).
#
#   samples (sim.detection_samples, frames, seed 2) -> detect (hogcn.detect_svm, sliding)
#                                                    -> evaluate (eval.detection, frames, iou 0.5)
#
#   build/bin/visionpipe run pipelines/cooperative/frames-detector-hog.yaml --output out/cooperative/frames-hog
# Measured (80 robots): HOG AP 99.11 %, HOG + CN AP 99.65 %; recall 100 %, precision 80 % for both.
name: cooperative-frames-detector-hog
description: >
  Precision / recall / AP at IoU 0.5 of the HOG-only robot detector on 60 synthetic frames (seed 2).
nodes:
  - id: samples
    stage: sim.detection_samples
    params: {kind: frames, count: 60, seed: 2, width: 640, height: 480}
  - id: detect
    stage: hogcn.detect_svm
    params: {model: ../../out/cooperative/hog-synthetic-frames.json, features: hog, window_px: 64, cell_px: 8,
             mode: sliding, min_object_px: 32, scale_step: 1.2, stride_cells: 1, score_threshold: -0.5,
             nms_threshold: 0.3, max_detections: 10}
    inputs: {image: samples.image}
  - id: evaluate
    stage: eval.detection
    params: {mode: frames, iou: 0.5}
    inputs: {detections: detect.detections, truth: samples.truth}

# The paper's recognition rate on REAL data, HOG-only features: the held-back test part (the
# crops of 25 % of the source frames, split_seed 1: 90 positive + 342 negative crops) of the
# RoboCup ball crops (see ball-train-hog.yaml for the set and the split), each classified as a whole
# (hogcn.detect_svm, whole_image) and scored by eval.detection in crops mode.
#
#   crops (io.labelled_images, split_part test) -> detect (hogcn.detect_svm, whole_image)
#                                                -> evaluate (eval.detection, crops) -> metrics.json
#
# The model is the one ball-train-hog.yaml writes with --output out/cooperative from the
# repository root; another one with --set detect.model=PATH.
#   build/bin/visionpipe run pipelines/cooperative/ball-detector-hog.yaml --output out/cooperative/ball-hog
# ball-detector-hogcn.yaml is this file with the HOG + Colour Names model.
# Measured: recognition rate HOG 96.06 % (415/432), HOG + CN 98.15 % (424/432).
name: cooperative-ball-detector-hog
description: >
  Recognition rate of the HOG-only SVM on the crops of the held-back 25 % of the source frames (real RoboCup ball crops).
nodes:
  - id: crops
    stage: io.labelled_images
    params:
      positives: ${data}/detect/robocup_msl_ball/pos
      negatives: ${data}/detect/robocup_msl_ball/neg
      crop_label_name: ball
      split_fraction: 0.25
      split_seed: 1
      groups: ["${data}/detect/robocup_msl_ball/pos.csv", "${data}/detect/robocup_msl_ball/neg.csv"]
      split_part: test
  - id: detect
    stage: hogcn.detect_svm
    params: {model: ../../out/cooperative/hog-ball.json, features: hog, window_px: 32, cell_px: 4,
             mode: whole_image, score_threshold: 0}
    inputs: {image: crops.image}
  - id: evaluate
    stage: eval.detection
    params: {mode: crops}
    inputs: {detections: detect.detections, truth: crops.truth}

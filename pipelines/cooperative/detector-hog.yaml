# The paper's recognition-rate measure on SYNTHETIC data, HOG-only features: 200 test crops from
# sim.detection_samples with another seed (2) than the training set (1), each classified as a
# whole (hogcn.detect_svm, mode whole_image: one detection when the SVM score >= score_threshold), scored
# by eval.detection in crops mode (recognition_rate_pct = correctly classified crops / crops, plus
# precision, recall and the AP of the crops ranked by score).
#
#   samples (sim.detection_samples, seed 2) -> detect (hogcn.detect_svm, whole_image)
#                                           -> evaluate (eval.detection, crops) -> metrics.json
#
# The model is the one train-hog.yaml writes when run with --output out/cooperative from the
# repository root (../../out/cooperative/hog-synthetic.json from this file); another one with
#   --set detect.model=PATH
#   build/bin/visionpipe run pipelines/cooperative/detector-hog.yaml --output out/cooperative/hog
# detector-hogcn.yaml is this file with the HOG + Colour Names model.
# Measured (this 2-core machine): recognition rate HOG 88.50 % (177/200), HOG + CN 92.50 % (185/200);
# the paper: 73.08 % vs 89.26 % on its 200 test images.
name: cooperative-detector-hog
description: >
  Recognition rate of the HOG-only SVM on 200 synthetic test crops (seed 2).
nodes:
  - id: samples
    stage: sim.detection_samples
    params: {kind: crops, count: 200, seed: 2, size: 64, positive_fraction: 0.5}
  - id: detect
    stage: hogcn.detect_svm
    params: {model: ../../out/cooperative/hog-synthetic.json, features: hog, window_px: 64, cell_px: 8,
             mode: whole_image, score_threshold: 0}
    inputs: {image: samples.image}
  - id: evaluate
    stage: eval.detection
    params: {mode: crops}
    inputs: {detections: detect.detections, truth: samples.truth}

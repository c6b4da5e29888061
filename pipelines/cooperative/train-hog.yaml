# The cooperative-localisation paper's detector (RGB-D + IMU cooperative localization, section 3):
# training of the HOG-only linear SVM on SYNTHETIC robot crops from sim.detection_samples
# (seed 1 = the training set; the detector pipelines test on seed 2, never seen here).
#
#   samples (sim.detection_samples, crops) -> train (hogcn.train_svm, features: hog)
#                                           -> <output>/hog-synthetic.json
#
# Run from the repository root, so that detector-hog.yaml finds the model at its default path:
#   build/bin/visionpipe run pipelines/cooperative/train-hog.yaml --output out/cooperative
#   build/bin/visionpipe run pipelines/cooperative/detector-hog.yaml --output out/cooperative/hog
# train-hogcn.yaml is this file with HOG + Colour Names features.
name: cooperative-train-hog
description: >
  Trains the HOG-only linear SVM on 600 synthetic 64x64 robot / negative crops (seed 1).
nodes:
  - id: samples
    stage: sim.detection_samples
    params: {kind: crops, count: 600, seed: 1, size: 64, positive_fraction: 0.5}
  - id: train
    stage: hogcn.train_svm
    params: {model: hog-synthetic.json, features: hog, window_px: 64, cell_px: 8, C: 1,
             random_negatives_per_frame: 0}
    inputs: {image: samples.image, truth: samples.truth}

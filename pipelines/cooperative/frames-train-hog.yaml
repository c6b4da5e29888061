# The sliding-window form of the paper's detector on SYNTHETIC full frames: 150 640x480 frames of
# sim.detection_samples (seed 1; 0-3 robots and 0-6 stones / corals / fish per frame, clear,
# stained or hazy water). Every robot box is a positive (mirrored too), random background windows
# negatives, then one round of hard-negative mining over the stored frames.
#
#   samples (sim.detection_samples, frames) -> train (hogcn.train_svm, features: hog)
#                                            -> <output>/hog-synthetic-frames.json
#
#   build/bin/visionpipe run pipelines/cooperative/frames-train-hog.yaml --output out/cooperative
#   build/bin/visionpipe run pipelines/cooperative/frames-detector-hog.yaml --output out/cooperative/frames-hog
# frames-train-hogcn.yaml is this file with HOG + Colour Names features.
name: cooperative-frames-train-hog
description: >
  Trains the HOG-only sliding-window robot detector on 150 synthetic frames (seed 1).
nodes:
  - id: samples
    stage: sim.detection_samples
    params: {kind: frames, count: 150, seed: 1, width: 640, height: 480}
  - id: train
    stage: hogcn.train_svm
    params: {model: hog-synthetic-frames.json, features: hog, window_px: 64, cell_px: 8, C: 1,
             min_positive_px: 8, random_negatives_per_frame: 10, mining_rounds: 1,
             mining_min_object_px: 32, mining_max_per_frame: 10}
    inputs: {image: samples.image, truth: samples.truth}

# Training crops for the robot detectors (issue 6): 1000 labelled 64x64 crops, half robots (the
# 350 mm shell with coloured caps), half negatives (stones, corals, fish, plain background), in clear,
# stained and hazy water, as in the HOG+CN paper's 500 + 500 training images. Written as
# <output>/detection-crops-train/{pos,neg}/*.png + list.txt, which io.labelled_images reads back.
# The test set is detection_crops_testset.yaml (seed 2: disjoint, 200 crops as the paper's test set).
name: detection-crops-dataset
description: 1000 synthetic 64x64 crops (robots vs stones, corals, fish, background; clear/stained/hazy water), seed 1
nodes:
  - id: samples
    stage: sim.detection_samples
    params: {kind: crops, count: 1000, seed: 1, size: 64, positive_fraction: 0.5}
  - id: save
    stage: io.labelled_image_writer
    params: {directory: detection-crops-train, layout: crops}
    inputs: {image: samples.image, truth: samples.truth}

# Test crops for the robot detectors: 200 crops from seed 2 (never the training seed 1), half robots,
# written to <output>/detection-crops-test/{pos,neg}/.
name: detection-crops-testset
description: 200 synthetic 64x64 test crops, seed 2 (disjoint from the seed-1 training set)
extends: detection_crops_dataset.yaml
nodes:
  - id: samples
    params: {count: 200, seed: 2}
  - id: save
    params: {directory: detection-crops-test}

# The robot detector of two-robots-hog.yaml, trained on renders of the two-robot scene's training
# variant (share/scenes/cooperative_two_robots_train.yaml: robot 2 at 60 random positions and
# yaws, never the 30 test positions). Robot 2's box in rgb1 (the renderer's) is the positive
# (mirrored too), random background windows of the pool the negatives, then hard-negative mining.
#
#   scene (sim.scene, training variant) -> train (hogcn.train_svm, features: hog)
#          image.0, boxes.0               -> <output>/hog-two-robots.json
#
#   build/bin/visionpipe run pipelines/cooperative/train-two-robots-hog.yaml --output out/two-robots-train
# share/models/hog-two-robots.json is this run's output (share/models/README.md).
name: cooperative-train-two-robots-hog
description: >
  Trains the HOG-only sliding-window robot detector on 60 renders of the two-robot scene's training variant.
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/cooperative_two_robots_train.yaml}
  - id: train
    stage: hogcn.train_svm
    params: {model: hog-two-robots.json, features: hog, window_px: 64, cell_px: 8, C: 1,
             min_positive_px: 32, random_negatives_per_frame: 10, mining_rounds: 1,
             mining_min_object_px: 120, mining_max_per_frame: 10}
    inputs: {image: scene.image.0, truth: scene.boxes.0}

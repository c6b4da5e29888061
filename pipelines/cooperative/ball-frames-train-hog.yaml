# The paper's detector as a sliding-window detector on REAL full frames: the 608x800 RoboCup MSL
# frames of the shared data folder with their YOLO labels (class 0 = ball; see
# ${data}/detect/robocup_msl_ball/README.txt; one frame has no label file and is skipped).
# io.labelled_images holds back 25 % of the 455 labelled frames (a hash of the file path and
# split_seed 1: 114 frames); this pipeline trains on the other 341 frames: every ball box a
# positive (mirrored too), random background windows of every frame negatives, then three rounds
# of hard-negative mining over the stored frames (up to 20 per frame and round: one round of 10
# left background windows scoring far above the balls, AP 0.83 % for HOG). Trained on frames rather than on the pos/neg crops,
# because those crops were cut from the same frames: the test frames would leak into training.
#
#   frames (io.labelled_images, classes [0], split_part train) -> train (hogcn.train_svm, hog)
#                                                               -> <output>/hog-ball-frames.json
#
#   build/bin/visionpipe run pipelines/cooperative/ball-frames-train-hog.yaml --output out/cooperative
#   build/bin/visionpipe run pipelines/cooperative/ball-frames-detector-hog.yaml --output out/cooperative/ball-frames-hog
# ball-frames-train-hogcn.yaml is this file with HOG + Colour Names features.
name: cooperative-ball-frames-train-hog
description: >
  Trains the HOG-only sliding-window ball detector on 75 % of the real RoboCup frames.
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
      split_part: train
  - id: train
    stage: hogcn.train_svm
    params: {model: hog-ball-frames.json, features: hog, window_px: 32, cell_px: 4, C: 1,
             min_positive_px: 4, random_negatives_per_frame: 10, mining_rounds: 3,
             mining_min_object_px: 12, mining_max_per_frame: 20, max_stored_frames: 400}
    inputs: {image: frames.image, truth: frames.truth}

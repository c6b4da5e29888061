# The paper's detector on REAL data: the RoboCup Middle-Size-League ball crops of the shared data
# folder (${data}/detect/robocup_msl_ball: --var data=DIR or VISIONPIPE_DATA, see share/datasets.yaml;
# not part of the repository: see its README.txt). 373 positive and 1365 negative
# 32x32 crops (pos/, neg/, derived there from 456 labelled 608x800 frames). io.labelled_images
# holds back a test part by SOURCE FRAME (`groups`: pos.csv / neg.csv name the frame each crop was
# cut from): 25 % of the frames, chosen by a hash of the frame's path and split_seed 1 (114
# frames), give the test crops (90 positive + 342 negative); this pipeline trains on the crops of
# the other frames (283 + 1023). So no frame has crops on both sides.
#
#   crops (io.labelled_images, split_part train) -> train (hogcn.train_svm, features: hog)
#                                                 -> <output>/hog-ball.json
#
# Run from the repository root, so that ball-detector-hog.yaml finds the model:
#   build/bin/visionpipe run pipelines/cooperative/ball-train-hog.yaml --output out/cooperative
#   build/bin/visionpipe run pipelines/cooperative/ball-detector-hog.yaml --output out/cooperative/ball-hog
# ball-train-hogcn.yaml is this file with HOG + Colour Names features.
name: cooperative-ball-train-hog
description: >
  Trains the HOG-only linear SVM on the crops of 75 % of the source frames of the real RoboCup ball crops.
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
      split_part: train
  - id: train
    stage: hogcn.train_svm
    params: {model: hog-ball.json, features: hog, window_px: 32, cell_px: 4, C: 1,
             random_negatives_per_frame: 0, flip_positives: true}
    inputs: {image: crops.image, truth: crops.truth}

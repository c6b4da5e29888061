# The HOG + Colour Names sliding-window SVM (hogcn.train_svm, the cooperative paper's detector)
# trained on the detector network's training frames, so that detector-hogcn.yaml compares the two
# detectors on the robot's data: the 640 robot frames detector-training-data.yaml writes to
# train/robot (land and underwater looks, cameras 0, 2, 4, 6 of the panoramic training scenes),
# read back by io.labelled_images. Not retrained on the amphibious and formation targets' 480
# frames the network also learnt from (train/amphibious*, train/formation): at 1-3 s a frame,
# scoring it again on every held-back set did not fit the issue's session; detector-net.yaml's
# table gives its figures on those targets as trained on the robot alone.
# Every robot box is a positive (mirrored too), random background windows negatives, then one
# round of hard-negative mining. Boxes the image border cuts to a sliver (a side under 12 px) are
# left out of the positives (small_positives: skip), since a sliver scaled to the window is not a
# picture of the robot.
#
#   build/bin/visionpipe run pipelines/panoramic/detector-training-data.yaml --output out/panoramic/net-data
#   build/bin/visionpipe run pipelines/panoramic/train-hogcn.yaml --output out/panoramic/hogcn-train
# share/models/hogcn-panoramic.json is this run's output (share/models/README.md); another set:
#   --var train_set=PATH (relative to this file, or absolute).
name: panoramic-train-hogcn
description: >
  Trains the HOG + Colour Names sliding-window SVM on the detector network's 640 robot training frames of the panoramic rig.
vars:
  train_set: ../../out/panoramic/net-data/train/robot
nodes:
  - id: frames
    stage: io.labelled_images
    params: {frames: "${train_set}", recursive: true}
  - id: train
    stage: hogcn.train_svm
    params: {model: hogcn-panoramic.json, features: hog+cn, window_px: 32, cell_px: 4, C: 1,
             min_positive_px: 12, small_positives: skip, random_negatives_per_frame: 10, mining_rounds: 1,
             mining_min_object_px: 24, mining_max_per_frame: 10, max_stored_frames: 320}
    inputs: {image: frames.image, truth: frames.truth}

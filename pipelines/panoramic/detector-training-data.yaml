# Training frames of the detector network (share/training/train_detector.py), rendered by
# visionpipe: the panoramic rig's training scenes, on land (share/scenes/panoramic_robot_train.yaml,
# robot positions drawn with seeds 11-14) and under water (panoramic_robot_train_underwater.yaml,
# seeds 21-24), 80 frames each, the robot 0.8-2.6 m out in front of each pair in turn. The left
# camera of every pair (0, 2, 4, 6: the right one sees nearly the same picture 10 cm aside) is
# written with the renderer's box of the robot as a YOLO label set (io.labelled_image_writer:
# <output>/train/<look>/cam<k>/000000.ppm + .txt, list.txt, obj.names): 640 frames, the robot in
# about half of them (the pair it is in front of, and the neighbours' wide views), partly cut by the
# image border in some. PPM, because the training script reads images with numpy alone.
# The held-back frames are detector-test-data.yaml's (other positions: seeds 1-4 and the circling).
#
#   build/bin/visionpipe run pipelines/panoramic/detector-training-data.yaml --output out/panoramic/net-data
#   build/bin/visionpipe run pipelines/panoramic/detector-test-data.yaml --output out/panoramic/net-data
#   /usr/bin/python3 share/training/train_detector.py --train out/panoramic/net-data/train \
#       --test out/panoramic/net-data/test/land --test out/panoramic/net-data/test/underwater \
#       --output out/panoramic/net-model
name: panoramic-detector-training-data
description: >
  Renders the detector network's training frames (land and underwater looks, four cameras) with the robot's boxes as YOLO label sets.
vars:
  set: train
nodes:
  - id: land
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot_train.yaml}
  - id: water
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot_train_underwater.yaml}
  - id: land_cam0
    stage: io.labelled_image_writer
    params: {directory: ${set}/land/cam0, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.0, truth: land.boxes.0}
  - id: land_cam2
    stage: io.labelled_image_writer
    params: {directory: ${set}/land/cam2, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.2, truth: land.boxes.2}
  - id: land_cam4
    stage: io.labelled_image_writer
    params: {directory: ${set}/land/cam4, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.4, truth: land.boxes.4}
  - id: land_cam6
    stage: io.labelled_image_writer
    params: {directory: ${set}/land/cam6, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.6, truth: land.boxes.6}
  - id: underwater_cam0
    stage: io.labelled_image_writer
    params: {directory: ${set}/underwater/cam0, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.0, truth: water.boxes.0}
  - id: underwater_cam2
    stage: io.labelled_image_writer
    params: {directory: ${set}/underwater/cam2, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.2, truth: water.boxes.2}
  - id: underwater_cam4
    stage: io.labelled_image_writer
    params: {directory: ${set}/underwater/cam4, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.4, truth: water.boxes.4}
  - id: underwater_cam6
    stage: io.labelled_image_writer
    params: {directory: ${set}/underwater/cam6, filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.6, truth: water.boxes.6}

# Training frames of the detector network (share/training/train_detector.py), rendered by
# visionpipe: the panoramic rig's training scenes, on land (share/scenes/panoramic_robot_train.yaml,
# robot positions drawn with seeds 11-14) and under water (panoramic_robot_train_underwater.yaml,
# seeds 21-24), 80 frames each, the robot 0.8-2.6 m out in front of each pair in turn. The scenes
# have the left camera of every pair (the right one sees nearly the same picture 10 cm aside),
# each written with the renderer's box of the robot as a YOLO label set (io.labelled_image_writer:
# <output>/train/robot/<look>/pair<k>/000000.ppm + .txt, list.txt, obj.names): 640 frames, the robot
# in about half of them (the pair it is in front of, and the neighbours' wide views), partly cut by
# the image border in some. PPM, because the training script reads images with numpy alone. Then
# the amphibious run's and the formation's targets (below): 480 frames more, 1120 in all, 817 boxes.
# The held-back frames are detector-test-data.yaml's (other positions: seeds 1-4 and the circling,
# and the amphibious and formation runs' own).
#
#   build/bin/visionpipe run pipelines/panoramic/detector-training-data.yaml --output out/panoramic/net-data
#   build/bin/visionpipe run pipelines/panoramic/detector-test-data.yaml --output out/panoramic/net-data
#   /usr/bin/python3 share/training/train_detector.py --train out/panoramic/net-data/train \
#       --test out/panoramic/net-data/test/land --test out/panoramic/net-data/test/underwater \
#       --test out/panoramic/net-data/test/amphibious --test out/panoramic/net-data/test/formation \
#       --output out/panoramic/net-model --epochs 6   (the exact command: share/models/panoramic-robot-net.json)
name: panoramic-detector-training-data
description: >
  Renders the detector network's training frames (the robot, the amphibious and the formation targets; land and underwater looks, four cameras) as YOLO label sets.
vars:
  set: train
nodes:
  - id: land
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot_train.yaml}
  - id: water
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot_train_underwater.yaml}
  - id: land_pair0
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/land/pair0", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.0, truth: land.boxes.0}
  - id: land_pair1
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/land/pair1", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.1, truth: land.boxes.1}
  - id: land_pair2
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/land/pair2", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.2, truth: land.boxes.2}
  - id: land_pair3
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/land/pair3", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.3, truth: land.boxes.3}
  - id: underwater_pair0
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/underwater/pair0", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.0, truth: water.boxes.0}
  - id: underwater_pair1
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/underwater/pair1", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.1, truth: water.boxes.1}
  - id: underwater_pair2
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/underwater/pair2", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.2, truth: water.boxes.2}
  - id: underwater_pair3
    stage: io.labelled_image_writer
    params: {directory: "${set}/robot/underwater/pair3", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.3, truth: water.boxes.3}
  # The amphibious run's and the formation's targets (grey spheres without marks): in the air
  # (panoramic_amphibious_train.yaml: seeds 31-34), under water through the flat ports
  # (panoramic_amphibious_train_underwater.yaml: seeds 41-44) and the formation's two looks over
  # the robot scenes' floor (panoramic_formation_train.yaml: seeds 51-54), 40 frames each, a target
  # in front of every pair in every frame (the label is the target's index: every box is a robot).
  - id: amphibious
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_amphibious_train.yaml}
  - id: amphibious_water
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_amphibious_train_underwater.yaml}
  - id: formation
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_formation_train.yaml}
  - id: amphibious_pair0
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious/pair0", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious.image.0, truth: amphibious.boxes.0}
  - id: amphibious_pair1
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious/pair1", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious.image.1, truth: amphibious.boxes.1}
  - id: amphibious_pair2
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious/pair2", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious.image.2, truth: amphibious.boxes.2}
  - id: amphibious_pair3
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious/pair3", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious.image.3, truth: amphibious.boxes.3}
  - id: amphibious_underwater_pair0
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious_underwater/pair0", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious_water.image.0, truth: amphibious_water.boxes.0}
  - id: amphibious_underwater_pair1
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious_underwater/pair1", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious_water.image.1, truth: amphibious_water.boxes.1}
  - id: amphibious_underwater_pair2
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious_underwater/pair2", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious_water.image.2, truth: amphibious_water.boxes.2}
  - id: amphibious_underwater_pair3
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious_underwater/pair3", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious_water.image.3, truth: amphibious_water.boxes.3}
  - id: formation_pair0
    stage: io.labelled_image_writer
    params: {directory: "${set}/formation/pair0", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: formation.image.0, truth: formation.boxes.0}
  - id: formation_pair1
    stage: io.labelled_image_writer
    params: {directory: "${set}/formation/pair1", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: formation.image.1, truth: formation.boxes.1}
  - id: formation_pair2
    stage: io.labelled_image_writer
    params: {directory: "${set}/formation/pair2", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: formation.image.2, truth: formation.boxes.2}
  - id: formation_pair3
    stage: io.labelled_image_writer
    params: {directory: "${set}/formation/pair3", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: formation.image.3, truth: formation.boxes.3}

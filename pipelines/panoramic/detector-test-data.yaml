# Held-back frames of the detector network, written to disk for the training script's own AP
# (share/training/train_detector.py --test): camera 0 (pair 0, left) of the panoramic scene
# itself, on land (share/scenes/panoramic_robot_cam0.yaml: panoramic_robot.yaml's camera 0, robot
# positions drawn with seeds 1-4, then circling the rig at 1.5 m) and under water
# (panoramic_robot_underwater_cam0.yaml: the same positions),
# 160 frames each; none of these positions is a training one (detector-training-data.yaml: seeds
# 11-14 and 21-24). The same frames detector-net.yaml and its variants score with eval.detection.
#
#   build/bin/visionpipe run pipelines/panoramic/detector-test-data.yaml --output out/panoramic/net-data
name: panoramic-detector-test-data
description: >
  Writes the detector comparison's held-back frames (camera 0 of the panoramic scene, land and underwater) as YOLO label sets.
vars:
  set: test
nodes:
  - id: land
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot_cam0.yaml}
  - id: water
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot_underwater_cam0.yaml}
  - id: write_land
    stage: io.labelled_image_writer
    params: {directory: "${set}/land", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: land.image.0, truth: land.boxes.0}
  - id: write_underwater
    stage: io.labelled_image_writer
    params: {directory: "${set}/underwater", filename: "{index:06}.ppm", names: [robot]}
    inputs: {image: water.image.0, truth: water.boxes.0}
  # The amphibious run's and the formation's targets, held back the same way: camera 0 of
  # panoramic_amphibious.yaml (share/scenes/panoramic_amphibious_cam0.yaml: land -> water -> land,
  # 160 frames, target 0 in every one) and the left cameras of pairs I and II of
  # panoramic_formation.yaml (panoramic_formation_cam0.yaml: robot 0 in camera 0, robot 1 in
  # camera 1, 40 frames each); none is a training position (seeds 31-34, 41-44, 51-54).
  - id: amphibious
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_amphibious_cam0.yaml}
  - id: formation
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_formation_cam0.yaml}
  - id: write_amphibious
    stage: io.labelled_image_writer
    params: {directory: "${set}/amphibious", filename: "{index:06}.ppm", names: [target0, target1, target2, target3]}
    inputs: {image: amphibious.image.0, truth: amphibious.boxes.0}
  - id: write_formation_robot0
    stage: io.labelled_image_writer
    params: {directory: "${set}/formation/robot0", filename: "{index:06}.ppm", names: [robot0, robot1]}
    inputs: {image: formation.image.0, truth: formation.boxes.0}
  - id: write_formation_robot1
    stage: io.labelled_image_writer
    params: {directory: "${set}/formation/robot1", filename: "{index:06}.ppm", names: [robot0, robot1]}
    inputs: {image: formation.image.1, truth: formation.boxes.1}

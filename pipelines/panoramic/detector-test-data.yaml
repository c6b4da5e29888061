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

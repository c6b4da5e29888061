# Writes scenario 2 (share/scenes/panoramic_robot.yaml: the eight-camera panoramic rig, a 300 mm
# target robot at 20 random positions in front of each pair, then circling twice) as a dataset:
# eight image streams, four exact disparity streams and JSON ground truth per frame.
#
# Run: visionpipe run pipelines/sim/panoramic_robot_dataset.yaml --output out/panoramic
name: sim-panoramic-robot-dataset
description: scenario 2 (panoramic robot) rendered to PNG/PFM/JSON files
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/panoramic_robot.yaml}
  - id: save
    stage: sim.dataset_writer
    params: {directory: panoramic_robot, png_compression: 1}
    inputs:
      truth: scene.truth
      image: [scene.image.0, scene.image.1, scene.image.2, scene.image.3,
             scene.image.4, scene.image.5, scene.image.6, scene.image.7]
      disparity: [scene.disparity.0, scene.disparity.1, scene.disparity.2, scene.disparity.3]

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
      image0: scene.image0
      image1: scene.image1
      image2: scene.image2
      image3: scene.image3
      image4: scene.image4
      image5: scene.image5
      image6: scene.image6
      image7: scene.image7
      disparity0: scene.disparity0
      disparity1: scene.disparity1
      disparity2: scene.disparity2
      disparity3: scene.disparity3

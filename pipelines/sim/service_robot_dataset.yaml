# Writes scenario 4 (share/scenes/service_robot.yaml: a ceiling camera over a room, a robot with a
# head mark and a head stereo pair driving to a table with a marked plate) as a dataset: the three
# cameras' PNG images, the head pair's exact disparity, JSON ground truth per frame.
#
# Run: visionpipe run pipelines/sim/service_robot_dataset.yaml --output out/service
name: sim-service-robot-dataset
description: scenario 4 (service robot) rendered to PNG/PFM/JSON files
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/service_robot.yaml}
  - id: save
    stage: sim.dataset_writer
    params: {directory: service_robot, png_compression: 1}
    inputs:
      truth: scene.truth
      image0: scene.image0
      image1: scene.image1
      image2: scene.image2
      disparity0: scene.disparity0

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
      image: [scene.image.0, scene.image.1, scene.image.2]
      disparity: [scene.disparity.0]

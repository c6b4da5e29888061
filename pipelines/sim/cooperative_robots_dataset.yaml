# Writes scenario 3 (share/scenes/cooperative_robots.yaml: three 350 mm spherical robots in a pool,
# the middle one yawing 31 -> 138 deg over 25 s) as an RGB-D dataset: colour PNG and PFM depth of
# each robot's camera, JSON ground truth (poses, IMU, pressure) per frame.
#
# Run: visionpipe run pipelines/sim/cooperative_robots_dataset.yaml --output out/cooperative
name: sim-cooperative-robots-dataset
description: scenario 3 (cooperative robots, RGB-D) rendered to PNG/PFM/JSON files
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/cooperative_robots.yaml}
  - id: save
    stage: sim.dataset_writer
    params: {directory: cooperative_robots, png_compression: 1}
    inputs:
      truth: scene.truth
      image: [scene.image.0, scene.image.1, scene.image.2]
      depth: [scene.depth.0, scene.depth.1, scene.depth.2]

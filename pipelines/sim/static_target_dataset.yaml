# Writes scenario 1 (share/scenes/static_target.yaml: a 40 mm ball at 10 positions 0.7 m in front
# of a 100 mm-baseline 2448 x 2048 pair) to disk as a dataset: PNG images, PFM depth and exact
# disparity, JSON ground truth per frame (layout in plugins/sim/dataset_writer.hpp).
#
# Run: visionpipe run pipelines/sim/static_target_dataset.yaml --output out/static_target
name: sim-static-target-dataset
description: scenario 1 (static target) rendered to PNG/PFM/JSON files
nodes:
  - id: scene
    stage: sim.scene
    params: {scene: ../../share/scenes/static_target.yaml}
  - id: save
    stage: sim.dataset_writer
    params: {directory: static_target, png_compression: 1}
    inputs:
      truth: scene.truth
      image: [scene.image.0, scene.image.1]
      depth: [scene.depth.0, scene.depth.1]
      disparity: [scene.disparity.0]

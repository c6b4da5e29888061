# pairs.yaml as the panoramic paper's cameras deliver their views (its Fig. 6): each binocular USB
# camera gives one frame with its left and right views side by side (image.join plays the camera
# here), which the pipeline first splits and scales (image.split: "preprocess images, including
# splitting, scaling"). At scale 1 the split views are the rendered ones, pixel for pixel, so every
# pair's figures equal pairs.yaml's; --set split0.scale=0.5 (each split<k>) and the matching
# calibration measure what halving the views costs.
# Run: visionpipe run pipelines/panoramic/pairs-side-by-side.yaml --output out/panoramic-side-by-side
name: panoramic-pairs-side-by-side
description: pairs.yaml from side-by-side binocular frames, split (and scaled) before the pairs
extends: pairs.yaml
nodes:
  - {id: capture0, stage: image.join, params: {columns: 2, camera: pair0}, inputs: {images: [scene.image.0, scene.image.1]}}
  - {id: capture1, stage: image.join, params: {columns: 2, camera: pair1}, inputs: {images: [scene.image.2, scene.image.3]}}
  - {id: capture2, stage: image.join, params: {columns: 2, camera: pair2}, inputs: {images: [scene.image.4, scene.image.5]}}
  - {id: capture3, stage: image.join, params: {columns: 2, camera: pair3}, inputs: {images: [scene.image.6, scene.image.7]}}
  - {id: split0, stage: image.split, params: {columns: 2, names: [pair0_left, pair0_right]}, inputs: {image: capture0.image}}
  - {id: split1, stage: image.split, params: {columns: 2, names: [pair1_left, pair1_right]}, inputs: {image: capture1.image}}
  - {id: split2, stage: image.split, params: {columns: 2, names: [pair2_left, pair2_right]}, inputs: {image: capture2.image}}
  - {id: split3, stage: image.split, params: {columns: 2, names: [pair3_left, pair3_right]}, inputs: {image: capture3.image}}
  - id: pair
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, frame: $left_name}
        inputs: {left: split$pair.tiles.0, right: split$pair.tiles.1, boxes: scene.boxes.$left}

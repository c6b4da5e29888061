# pipelines/panoramic/pairs-side-by-side.yaml on four_targets.yaml: pair k sees target k.
extends: ../../../pipelines/panoramic/pairs-side-by-side.yaml
nodes:
  - id: scene
    params: {scene: four_targets.yaml}
  - id: pair
    for_each:
      rig: ../../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, target: $pair, frame: $left_name}
        inputs: {left: split$pair.tiles.0, right: split$pair.tiles.1, boxes: scene.boxes.$left}

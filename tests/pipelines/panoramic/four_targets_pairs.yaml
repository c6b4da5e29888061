# pipelines/panoramic/pairs.yaml on four_targets.yaml: pair k sees target k (object id k).
extends: ../../../pipelines/panoramic/pairs.yaml
nodes:
  - id: scene
    params: {scene: four_targets.yaml}
  - id: pair
    for_each:
      rig: ../../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, target: $pair, frame: $left_name}
        inputs: {left: scene.image.$left, right: scene.image.$right, boxes: scene.boxes.$left}

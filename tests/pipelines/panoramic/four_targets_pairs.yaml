# pipelines/panoramic/pairs.yaml on four_targets.yaml: pair k sees target k (object id k).
extends: ../../../pipelines/panoramic/pairs.yaml
nodes:
  - id: scene
    params: {scene: four_targets.yaml}
  - id: pair
    for_each:
      - params: {target: 0}
        inputs: {left: scene.image.0, right: scene.image.1, boxes: scene.boxes.0}
      - params: {target: 1}
        inputs: {left: scene.image.2, right: scene.image.3, boxes: scene.boxes.2}
      - params: {target: 2}
        inputs: {left: scene.image.4, right: scene.image.5, boxes: scene.boxes.4}
      - params: {target: 3}
        inputs: {left: scene.image.6, right: scene.image.7, boxes: scene.boxes.6}

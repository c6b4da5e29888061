# pipelines/panoramic/pairs.yaml on the benchmark's rig (640 x 480 per camera) and scene; pair k
# sees target k. The benchmark replaces the scene node by its replay of pre-rendered frames.
extends: ../../../pipelines/panoramic/pairs.yaml
nodes:
  - id: scene
    params: {scene: scene.yaml}
  - id: pair
    for_each:
      rig: rig_640x480.yaml
      each:
        params: {calibration: $calibration, target: $pair, frame: $left_name}
        inputs: {left: scene.image.$left, right: scene.image.$right, boxes: scene.boxes.$left}

# positions.yaml (the paper's 20 random positions in front of each pair) with the boxes found by
# the shipped detector network (share/models/panoramic-robot-net.onnx through detect.dnn, in each
# pair's left camera) instead of the renderer's: the paper's whole chain, detector included.
# The network runs at its training settings (detector-net.yaml) with score_threshold 0.5 and the
# best box only (one robot per pair).
# Figures (rmse_distance_m per pair beside the renderer's boxes): the README's panoramic section.
# Run: visionpipe run pipelines/panoramic/positions-net.yaml --output out/panoramic-positions-net
name: panoramic-positions-net
description: positions.yaml with the trained detector network's boxes
extends: positions.yaml
nodes:
  - id: net0
    stage: detect.dnn
    params: &network
      model: ../../share/models/panoramic-robot-net.onnx
      names: ../../share/models/panoramic-robot-net.names
      input_width: 448
      input_height: 208
      scale: 0.00392156862745098
      swap_rb: true
      resize: letterbox
      pad_value: 127
      decoding: yolo_raw
      score_threshold: 0.5
      nms_threshold: 0.4
      nms_per_class: false
      max_detections: 1
    inputs: {image: scene.image.0}
  - id: net1
    stage: detect.dnn
    params: *network
    inputs: {image: scene.image.2}
  - id: net2
    stage: detect.dnn
    params: *network
    inputs: {image: scene.image.4}
  - id: net3
    stage: detect.dnn
    params: *network
    inputs: {image: scene.image.6}
  - id: pair   # pair k's boxes: its left camera's network detections
    for_each:
      rig: ../../share/rigs/panoramic.yaml
      each:
        params: {calibration: $calibration, frame: $left_name}
        inputs: {left: scene.image.$left, right: scene.image.$right, boxes: net$pair.detections}

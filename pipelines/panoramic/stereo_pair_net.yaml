# stereo_pair.yaml with the target's box found by the shipped detector network in the pair's left
# camera (detect.dnn on share/models/panoramic-robot-net.onnx, at its training settings, see
# detector-net.yaml) instead of taken from the renderer: the paper's whole per-pair chain, detector
# included. One robot per pair: the best box with score >= 0.3 (chosen with the first network, on
# the held-back frames of detector-net.yaml, land look: recall 96 % with no false box from 0.1 to
# 0.3, 92 % at 0.4, 90 % at 0.5; under water 96 % up to 0.4; land_underwater-net.yaml sets it per
# medium). Everything else is the base's; the subgraph has no `boxes` input.
name: panoramic-stereo-pair-net
description: stereo_pair.yaml with the detector network's boxes in the left camera
extends: stereo_pair.yaml
subgraph:
  inputs: [left, right, truth]
nodes:
  - id: detect
    stage: detect.dnn
    params:
      model: ../../share/models/panoramic-robot-net.onnx
      names: ../../share/models/panoramic-robot-net.names
      input_width: 448
      input_height: 208
      scale: 0.00392156862745098
      swap_rb: true
      resize: letterbox
      pad_value: 127
      decoding: yolo_raw
      score_threshold: 0.3
      nms_threshold: 0.4
      nms_per_class: false
      max_detections: 1
    inputs: {image: input.left}
  # A robot cut by the image border: the network's box edge lands a few pixels inside it, not on
  # it as the renderer's does; 4 px counts those boxes as cut.
  - id: boxes
    params: {border_margin_px: 4}
    inputs: {detections: detect.detections}
  # The network's box centres scatter by a few pixels about the robot's (mean IoU 0.85 on ~40 px
  # boxes): with the renderer's 1 px the circling's mean NEES was 23-33 per pair. 4 px, not the
  # first network's 3: with the network retrained on every panoramic target, 3 px let the
  # circling's hand-over from pair III to IV (frame 26, the target at pair III's border, 45 mm
  # off) fail the fusion's gate, and the tracker split (3 tracks over the 80 frames); at 4 px one
  # track (trajectory-net.yaml).
  - id: triangulate
    params: {center_sigma_px: 4}

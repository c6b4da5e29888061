# The RoboCup ball (orange/yellow) by colour alone: detect.hsv (HSV box, opening, closing,
# connected components, area and fill-ratio limits) scored in frames mode (precision, recall, VOC
# AP at IoU 0.5) on the same 114 held-back real frames as the HOG detectors of
# pipelines/cooperative/ball-frames-detector-*.yaml (25 % held back, split_seed 1), so the figures
# compare. Needs no training. The thresholds come from the labelled balls' pixels (inner 70 % of
# every ball box at least 8 px wide): hue 12..35 holds 90 % of them, saturation >= 50 and
# value >= 100 about 75 %: over-exposed balls are pale, dark ones nearly black. The score is the
# region's area, so AP ranks big regions first.
#
#   frames (io.labelled_images, split_part test) -> ball (detect.hsv) -> evaluate (eval.detection)
#
#   build/bin/visionpipe run pipelines/detect/ball-hsv.yaml --output out/detect/ball-hsv
#   (all 455 labelled frames: add --set frames.split_part=all)
name: detect-ball-hsv
description: >
  Colour segmentation (HSV) of the RoboCup ball; precision / recall / AP at IoU 0.5 on 25 %
  held-back real frames.
nodes:
  - id: frames
    stage: io.labelled_images
    params:
      frames: ${data}/detect/robocup_msl_ball/images
      recursive: true
      names: ${data}/detect/robocup_msl_ball/obj.names
      classes: [0]
      missing_labels: skip
      split_fraction: 0.25
      split_seed: 1
      split_part: test
  - id: ball
    stage: detect.hsv
    params: {hue: [12, 35], saturation: [50, 255], value: [100, 255], open_kernel_px: 3, close_kernel_px: 5,
             min_area_px: 15, max_area_px: 40000, min_fill_ratio: 0.4, max_regions: 10, score: area,
             label: 0, label_name: ball}
    inputs: {image: frames.image}
  - id: evaluate
    stage: eval.detection
    params: {mode: frames, iou: 0.5}
    inputs: {detections: ball.detections, truth: frames.truth}

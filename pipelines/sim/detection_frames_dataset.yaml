# Full 640x480 frames for sliding-window detection (issue 6): 0..3 robots among 0..6 distractors
# (stones, corals, fish) per frame over a sand floor, in clear, stained and hazy water; one YOLO
# label line per robot ("0 cx cy w h", class 0 = robot) beside each PNG in
# <output>/detection-frames/, plus obj.names and list.txt. Use --set samples.seed=2 for a test set.
name: detection-frames-dataset
description: 100 synthetic 640x480 frames with robot boxes (YOLO labels) among stone/coral/fish distractors, seed 1
nodes:
  - id: samples
    stage: sim.detection_samples
    params: {kind: frames, count: 100, seed: 1, width: 640, height: 480, max_targets: 3, max_distractors: 6}
  - id: save
    stage: io.labelled_image_writer
    params: {directory: detection-frames, layout: frames, names: [robot]}
    inputs: {image: samples.image, truth: samples.truth}

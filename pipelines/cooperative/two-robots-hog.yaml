# two-robots.yaml with robot 2's box from the paper's detector (HOG-only here; two-robots-hogcn.yaml
# with HOG + Colour Names) in place of the renderer's (scene.boxes.0):
#
#   scene.image.0 (rgb1) ─ detect (hogcn.detect_svm, the strongest window) ─ locate ─ to_body ─ evaluate
#                                                     └ evaluate_boxes (eval.detection vs scene.boxes.0)
#
# The model is share/models/hog-two-robots.json, trained by train-two-robots-hog.yaml on 60 renders
# of the scene's training variant (share/scenes/cooperative_two_robots_train.yaml: robot 2 at
# random positions and yaws, never the 30 test positions); share/models/README.md has the record.
# label: 1 makes each detection robot 2 (object index 1), so depth.at_detections gives its point
# id 1 and eval.position pairs it with robot 2's truth; max_detections: 1, since there is one
# robot to find and a second box would be a second point with id 1.
#
# Measured on the 30 frames (robot 2 at 0.65-1.15 m; errors in robot 1's body frame, mm; paper
# axes X, Y, Z = body y, z, x as in two-robots.yaml's Table 4):
#                                        renderer box    HOG (this file)   HOG + CN (-hogcn)
#   robots found (IoU >= 0.5)               30 / 30         30 / 30           30 / 30
#   false positives (score >= 0)               -               0                 0
#   box IoU with the renderer's, mean/min    1 / 1        0.877 / 0.776     0.881 / 0.792
#   X lateral (body y), mean |e| / max    0.71 / 1.45     6.30 / 16.80      6.15 / 14.91
#   Y vertical (body z), mean |e| / max   0.71 / 1.17     9.35 / 26.31      8.85 / 26.31
#   Z depth (body x), mean |e| / max      1.00 / 1.50     1.33 / 2.70       1.27 / 2.70
#   3-D error, mean / max                 1.46 / 2.26    12.85 / 26.48     12.37 / 26.48
#   3-D error, std                           0.33            4.85              5.00
# (false positives: none either with max_detections 10.)
# (paper, real robots: 27.6 / 9.3 / 30.3 mm mean |e| per axis.) The error is the box's, not the
# depth's: the detector's boxes lie on a grid of windows one cell (8 px of the 64 px window, 1/8
# of the box side: 24-54 px here) apart, at sizes 5 % apart (scale_step 1.05; with HOG + CN, 1.1
# gave 14.8 mm mean, 1.2 16.4 mm), so the box centre, and with it the viewing ray, is off by up to
# a few % of the box side (a pixel is 0.9-1.8 mm at robot 2's centre); the depth (median of the
# box's central 20 %) still falls on the sphere, so the depth axis stays near the renderer-box
# figure. The vertical error has a bias (mean signed -4.6 mm HOG, -3.3 mm HOG + CN: the boxes sit
# a little low). HOG and HOG + CN pick nearly the same windows here (one white robot on a blue
# pool: the outline decides; colour helps more on the cluttered crops of detector-{hog,hogcn}.yaml).
# Detection: 60 ms (HOG) / 72 ms (HOG + CN) a frame, min_object_px 120 (robot 2's box: about 190-430 px).
# Bounds: tests/pipelines/cooperative/two_robots_test.cpp (DetectorBoxesLocateRobotTwo).
# Side by side: visionpipe compare pipelines/cooperative/two-robots.yaml \
#   pipelines/cooperative/two-robots-hog.yaml pipelines/cooperative/two-robots-hogcn.yaml --report out/x
# Another model: --var detector_model=PATH (e.g. out/two-robots-train/hog-two-robots.json).
extends: two-robots.yaml
name: cooperative-two-robots-hog
description: two-robot localisation, robot 2's box from the HOG-only sliding-window SVM detector
vars:
  detector_model: ../../share/models/hog-two-robots.json
nodes:
  - id: detect
    stage: hogcn.detect_svm
    params: {model: "${detector_model}", features: hog, window_px: 64, cell_px: 8, mode: sliding,
             min_object_px: 120, scale_step: 1.05, stride_cells: 1, score_threshold: 0, nms_threshold: 0.3,
             max_detections: 1, label: 1}
    inputs: {image: scene.image.0}
  - id: evaluate_boxes
    stage: eval.detection
    params: {mode: frames, iou: 0.5}
    inputs: {detections: detect.detections, truth: scene.boxes.0}
  # The detector's window has a margin around the robot and reaches past the image at the nearest
  # positions (robot 2 fills up to 430 of the 480 rows there): such a box is not cut by the border,
  # so every box is used (border_margin_px -1; the default would drop 4 of the 30).
  - id: locate
    params: {border_margin_px: -1}
    inputs: {detections: detect.detections}

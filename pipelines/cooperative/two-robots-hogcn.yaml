# two-robots-hog.yaml with the paper's HOG + Colour Names features (the detector of its section 3):
# model share/models/hogcn-two-robots.json, trained by train-two-robots-hogcn.yaml on the same 60
# renders of the training variant.
#
# Measured (30 frames; two-robots-hog.yaml's header has the table beside HOG and the renderer's
# box): 30 / 30 found, box IoU mean 0.881, min 0.792; 3-D error mean 12.37 mm, max 26.48 mm, std
# 5.00; mean |e| per axis: lateral (body y) 6.15, vertical (z) 8.85, depth (x) 1.27 mm.
extends: two-robots-hog.yaml
name: cooperative-two-robots-hogcn
description: two-robot localisation, robot 2's box from the HOG + Colour Names sliding-window SVM detector
vars:
  detector_model: ../../share/models/hogcn-two-robots.json
nodes:
  - id: detect
    params: {features: hog+cn}

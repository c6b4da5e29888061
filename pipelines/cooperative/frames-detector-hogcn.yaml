# frames-detector-hog.yaml with the HOG + Colour Names model; the same 60 test frames (seed 2).
#   build/bin/visionpipe run pipelines/cooperative/frames-detector-hogcn.yaml --output out/cooperative/frames-hogcn
extends: frames-detector-hog.yaml
name: cooperative-frames-detector-hogcn
description: >
  Precision / recall / AP at IoU 0.5 of the HOG + Colour Names robot detector on 60 synthetic frames (seed 2).
nodes:
  - id: detect
    params: {model: ../../out/cooperative/hogcn-synthetic-frames.json, features: hog+cn}

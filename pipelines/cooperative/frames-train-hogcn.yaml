# frames-train-hog.yaml with the paper's HOG + Colour Names features; the same 150 frames (seed 1).
#   build/bin/visionpipe run pipelines/cooperative/frames-train-hogcn.yaml --output out/cooperative
extends: frames-train-hog.yaml
name: cooperative-frames-train-hogcn
description: >
  Trains the HOG + Colour Names sliding-window robot detector on 150 synthetic frames (seed 1).
nodes:
  - id: train
    params: {model: hogcn-synthetic-frames.json, features: hog+cn}

# ball-frames-train-hog.yaml with the paper's HOG + Colour Names features; the same 341 frames.
#   build/bin/visionpipe run pipelines/cooperative/ball-frames-train-hogcn.yaml --output out/cooperative
extends: ball-frames-train-hog.yaml
name: cooperative-ball-frames-train-hogcn
description: >
  Trains the HOG + Colour Names sliding-window ball detector on 75 % of the real RoboCup frames.
nodes:
  - id: train
    params: {model: hogcn-ball-frames.json, features: hog+cn}

# train-two-robots-hog.yaml with the paper's HOG + Colour Names features; the same 60 renders.
#   build/bin/visionpipe run pipelines/cooperative/train-two-robots-hogcn.yaml --output out/two-robots-train
extends: train-two-robots-hog.yaml
name: cooperative-train-two-robots-hogcn
description: >
  Trains the HOG + Colour Names sliding-window robot detector on 60 renders of the two-robot scene's training variant.
nodes:
  - id: train
    params: {model: hogcn-two-robots.json, features: hog+cn}

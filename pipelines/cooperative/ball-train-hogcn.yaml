# ball-train-hog.yaml with the paper's HOG + Colour Names features; the same training part.
#   build/bin/visionpipe run pipelines/cooperative/ball-train-hogcn.yaml --output out/cooperative
extends: ball-train-hog.yaml
name: cooperative-ball-train-hogcn
description: >
  Trains the HOG + Colour Names linear SVM on the crops of 75 % of the source frames of the real RoboCup ball crops.
nodes:
  - id: train
    params: {model: hogcn-ball.json, features: hog+cn}

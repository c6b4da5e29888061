# ball-detector-hog.yaml with the HOG + Colour Names model of ball-train-hogcn.yaml; the same
# held-back test crops.
#   build/bin/visionpipe run pipelines/cooperative/ball-detector-hogcn.yaml --output out/cooperative/ball-hogcn
extends: ball-detector-hog.yaml
name: cooperative-ball-detector-hogcn
description: >
  Recognition rate of the HOG + Colour Names SVM on the crops of the held-back 25 % of the source frames (real RoboCup ball crops).
nodes:
  - id: detect
    params: {model: ../../out/cooperative/hogcn-ball.json, features: hog+cn}

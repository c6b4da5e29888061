# detector-hog.yaml with the HOG + Colour Names model of train-hogcn.yaml; the same 200 test crops.
#   build/bin/visionpipe run pipelines/cooperative/detector-hogcn.yaml --output out/cooperative/hogcn
extends: detector-hog.yaml
name: cooperative-detector-hogcn
description: >
  Recognition rate of the HOG + Colour Names SVM on 200 synthetic test crops (seed 2).
nodes:
  - id: detect
    params: {model: ../../out/cooperative/hogcn-synthetic.json, features: hog+cn}

# train-hog.yaml with the paper's HOG + Colour Names features (Eq. 1: 31 HOG + 11 Colour Names
# values per cell); the same 600 synthetic crops (seed 1).
#   build/bin/visionpipe run pipelines/cooperative/train-hogcn.yaml --output out/cooperative
extends: train-hog.yaml
name: cooperative-train-hogcn
description: >
  Trains the HOG + Colour Names linear SVM on 600 synthetic 64x64 robot / negative crops (seed 1).
nodes:
  - id: train
    params: {model: hogcn-synthetic.json, features: hog+cn}

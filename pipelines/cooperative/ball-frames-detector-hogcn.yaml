# ball-frames-detector-hog.yaml with the HOG + Colour Names model; the same 114 held-back frames.
#   build/bin/visionpipe run pipelines/cooperative/ball-frames-detector-hogcn.yaml --output out/cooperative/ball-frames-hogcn
extends: ball-frames-detector-hog.yaml
name: cooperative-ball-frames-detector-hogcn
description: >
  Precision / recall / AP at IoU 0.5 of the HOG + Colour Names ball detector on 25 % held-back real frames.
nodes:
  - id: detect
    params: {model: ../../out/cooperative/hogcn-ball-frames.json, features: hog+cn}

nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: match
    stage: stereo.sgbm
    params:
      p1: 10
      p2: 5
    inputs: {left: left.image, right: right.image}

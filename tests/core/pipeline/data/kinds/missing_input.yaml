nodes:
  - id: left
    stage: test.camera
  - id: match
    stage: stereo.bm
    inputs: {left: left.image}

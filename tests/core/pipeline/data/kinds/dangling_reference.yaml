nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: match
    stage: stereo.bm
    inputs: {left: lefft.image, right: right.image}

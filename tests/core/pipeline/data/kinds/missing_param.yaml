nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: rectify
    stage: test.rectify
    inputs: {left: left.image, right: right.image}

nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: match
    stage: stereo.sgmb
    inputs: {left: left.image, right: right.image}
  - id: view
    stage: test.recorder
    inputs: {in: match.disparity}

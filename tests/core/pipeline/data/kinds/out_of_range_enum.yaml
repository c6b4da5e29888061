nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: match
    stage: stereo.sgbm
    params: {mode: sgmb}
    inputs: {left: left.image, right: right.image}

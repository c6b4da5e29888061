nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: rectify
    stage: test.rectify
    params: {calibration: stereo.yml}
    inputs: {left: left.image, right: right.image}
  - id: match
    stage: stereo.bm
    inputs: {left: rectify.left, right: rectify.rigth}

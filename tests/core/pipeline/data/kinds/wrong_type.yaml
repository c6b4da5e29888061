nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: match
    stage: stereo.bm
    params:
      num_disparities: 3.5
    inputs: {left: left.image, right: right.image}

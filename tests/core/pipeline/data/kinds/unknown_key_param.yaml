nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: match
    stage: stereo.bm
    params: {num_disparites: 64}
    inputs: {left: left.image, right: right.image}

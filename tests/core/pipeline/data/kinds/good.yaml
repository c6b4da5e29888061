name: good
nodes:
  - id: left
    stage: test.camera
  - id: right
    stage: test.camera
  - id: match
    stage: stereo.bm
    inputs: {left: left.image, right: right.image}
  - id: save
    stage: test.writer
    inputs: {image: left.image}

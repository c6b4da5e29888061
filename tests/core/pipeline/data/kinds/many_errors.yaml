name: many
nodes:
  - id: left
    stage: test.camera
    params: {fps: 1000, colour: true}
  - id: right
    stage: test.camra
  - id: match
    stage: stereo.bm
    params: {num_disparities: 3.5, block_size: 4}
    inputs: {left: left.image, rigt: right.image}
  - id: save
    stage: test.writer
    inputs: {image: match.disparity}
  - id: left
    stage: test.camera

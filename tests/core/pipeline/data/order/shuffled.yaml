# Consumers before producers; two independent sources written b before a.
nodes:
  - id: sink
    stage: test.writer
    inputs: {image: blur.image, mask: cam_a.image}
  - id: blur
    stage: test.filter
    inputs: {image: cam_b.image}
  - id: cam_b
    stage: test.camera
  - id: cam_a
    stage: test.camera
  - id: log
    stage: test.recorder
    inputs: {in: cam_a.image}

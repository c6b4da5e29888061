nodes:
  - id: cam
    stage: test.camera
  - id: save
    stage: test.writer
    inputs: {image: cam.image, mask_: cam.image}

nodes:
  - id: cam
    stage: test.camera
  - id: view
    stage: test.recorder
    inputs: {in: cam.image}
  - id: cam
    stage: test.camera

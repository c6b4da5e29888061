nodes:
  - id: cam
    stage: test.camera
    param: {fps: 30}

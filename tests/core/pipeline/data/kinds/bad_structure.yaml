nodes:
  - id: cam
    stage: test.camera
    params: [fps, 30]

name: broken
nodes:
  - id: cam
    stage: test.camera
    params: {pattern: "a.png", fps: [1, 2}

# frames_test: a base whose camera entry derived.yaml replaces.
frames:
  - {child: camera, parent: body, translation: [0.1, 0, 0]}
  - {child: imu, parent: body, translation: [0, 0, 0.1]}
nodes:
  - id: cam
    stage: test.camera
    params: {pattern: "*.png"}
  - id: reframe
    stage: test.reframe
    params: {target_frame: camera}
    inputs: {image: cam.image}

nodes:
  - id: cam
    stage: test.camera
  - id: sharpen
    stage: test.filter
    inputs: {image: blur.image}
  - id: blur
    stage: test.filter
    inputs: {image: sharpen.image}
  - id: after
    stage: test.recorder
    inputs: {in: blur.image}
  - id: loop
    stage: test.filter
    inputs: {image: loop.image}
